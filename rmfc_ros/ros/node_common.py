# Copyright 2026 rmfc_ros maintainers
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.
"""What every node shares: topic names and QoS, parameter declaration with ranges, and
the environment defaults (DDS on this machine unless the user says otherwise)."""
from __future__ import annotations

import gc
import os
from contextlib import contextmanager

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from rmfc_ros.ros import EXECUTORS

# Reliable, keep-last 100: the lockstep loop must not lose a sample; depth covers bursts
# when a subscriber lags (the recorder). Names are relative so a namespace per vehicle works.
LOOP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
TOPICS = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "odom": "nav_msgs/msg/Odometry",
    "ground_truth/odom": "nav_msgs/msg/Odometry",
    "reference": "trajectory_msgs/msg/MultiDOFJointTrajectory",
    "disturbance": "geometry_msgs/msg/AccelStamped",
    "cmd_wrench": "geometry_msgs/msg/WrenchStamped",
    "ground_truth/disturbance": "geometry_msgs/msg/AccelStamped",
    "ground_truth/cmd_wrench": "geometry_msgs/msg/WrenchStamped",
    "diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}
# What viz_node and trajectory_node publish for RViz and Foxglove (recorded too); /tf
# only where tf2_msgs is installed. reference_path is sent once, transient local.
VIEW_TOPICS = {
    "reference_path": "nav_msgs/msg/Path",
    "flown_path": "nav_msgs/msg/Path",
    "markers": "visualization_msgs/msg/MarkerArray",
    "tracking_error": "geometry_msgs/msg/Vector3Stamped",
    "/tf": "tf2_msgs/msg/TFMessage",
}
LATCHED_TOPICS = ("reference_path",)


def view_topics() -> dict:
    """VIEW_TOPICS whose message package this installation has."""
    import importlib.util
    return {t: n for t, n in VIEW_TOPICS.items() if importlib.util.find_spec(n.split("/")[0]) is not None}


# /clock as rclcpp's ClockQoS publishes it (best effort, keep last 1): what `ros2 bag play
# --clock` and a realtime plant send. A subscriber takes it with
# qos_overrides./clock.subscription.reliability:=best_effort (clock_subscription).
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
                       durability=DurabilityPolicy.VOLATILE)
CLOCK_RELIABILITY_PARAMETER = "qos_overrides./clock.subscription.reliability"
# Node health (counters, link state, the run's outcome): the last status of each node is
# kept for late joiners, so a plant started after the others still hears that they are ready.
HEALTH_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                        reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# The recorder's progress: the newest sample it holds (lockstep flow control, plant_node).
PROGRESS_TOPIC = "recorder/progress"
# Strings and arrays a parameter may hold: a path or a name, never a payload.
MAX_PARAMETER_LENGTH = 4096


def default_environment() -> None:
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def declare(node, name, default, description, lo=None, hi=None, choices=None):
    """Declare a parameter with a descriptor (and a range for numbers) and return its value."""
    d = ParameterDescriptor(description=description + (f" (one of {choices})" if choices else ""))
    if isinstance(default, bool):
        pass
    elif isinstance(default, int) and lo is not None:
        d.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi), step=0)]
    elif isinstance(default, float) and lo is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)]
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
    try:
        # a managed node declares again on its next configure: the value set meanwhile counts
        value = (node.get_parameter(name) if node.has_parameter(name) else
                 node.declare_parameter(name, default, d)).value
    except InvalidParameterValueException as e:
        raise ValueError(f"parameter {name}: {e}") from None
    except InvalidParameterTypeException:
        kind = {bool: "true or false", int: "an integer", float: "a floating-point number "
                "(write 20.0, not 20)", str: "a string"}[type(default)]
        raise ValueError(f"parameter {name} must be {kind}") from None
    if choices is not None and value not in choices:
        raise ValueError(f"parameter {name}={value!r} must be one of {choices}")
    if isinstance(value, str) and len(value) > MAX_PARAMETER_LENGTH:
        raise ValueError(f"parameter {name} is {len(value)} characters long, at most "
                         f"{MAX_PARAMETER_LENGTH}")
    return value


def live_parameters(node, setters: dict, choices: dict | None = None, unlocked=None):
    """Make a node's parameters act or refuse: a name in `setters` is applied from the
    next sample (setter(value) stores it where the loop reads it); every other parameter
    is fixed for the run and a set_parameters call on it is refused with that reason,
    unless unlocked() says the node reads them later (a managed node before configure).
    Strings and arrays longer than MAX_PARAMETER_LENGTH are refused whatever their name.
    Ranges are rclpy's (the descriptors of `declare`); `choices`: {name: allowed values}."""
    choices = choices or {}

    def cb(params):
        for p in params:
            v = p.value
            if isinstance(v, (str, bytes, list, tuple)) and len(v) > MAX_PARAMETER_LENGTH:
                return SetParametersResult(successful=False, reason=f"{p.name}: longer than "
                                           f"{MAX_PARAMETER_LENGTH}")
            if p.name == "use_sim_time" or p.name.startswith("qos_overrides."):
                continue        # rclpy's own: the time source's, and read-only QoS overrides
            if p.name not in setters and not (unlocked and unlocked()):
                return SetParametersResult(successful=False, reason=f"{p.name} is fixed for the "
                                           "run: restart the node (or clean a managed one up) to change it")
            if p.name in choices and v not in choices[p.name]:
                return SetParametersResult(successful=False, reason=f"{p.name} must be one of "
                                           f"{choices[p.name]}")
        for p in params:
            if p.name in setters:
                setters[p.name](p.value)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(cb)


def clock_subscription(node, callback):
    """/clock, reliable (lockstep: every tick is a sample) unless the node is started with
    qos_overrides./clock.subscription.reliability:=best_effort (a replayed or realtime
    clock); depth and history may be overridden the same way."""
    from rosgraph_msgs.msg import Clock
    return node.create_subscription(Clock, "/clock", callback, **overridable(LOOP_QOS))


def overridable(qos: QoSProfile) -> dict:
    """create_subscription keywords for a subscription that takes qos_overrides: a copy of
    `qos` (rclpy writes the overrides into the profile it is given, and a shared one would
    carry them to every endpoint created after it in the process)."""
    from rclpy.qos_overriding_options import QoSOverridingOptions
    copy = QoSProfile(history=qos.history, depth=qos.depth, reliability=qos.reliability,
                      durability=qos.durability)
    return {"qos_profile": copy, "qos_overriding_options": QoSOverridingOptions.with_default_policies()}


def frames_from_params(node):
    """The vehicle's frame ids (messages.Frames) from the `frame_prefix` parameter."""
    from rmfc_ros.ros.messages import Frames
    prefix = declare(node, "frame_prefix", "", "prefix of the frame ids (odom, base_link), e.g. uav1/ "
                     "in a fleet; the same on every node of a vehicle")
    if prefix and not prefix.endswith("/"):
        raise ValueError(f"parameter frame_prefix={prefix!r} must end with '/' (e.g. uav1/)")
    return Frames(prefix)


def limits_from_params(node):
    """The input/output gates' bounds (safety.Limits), one parameter per field, live."""
    from dataclasses import fields

    from rmfc_ros.core.safety import Limits
    lim = Limits()
    setters = {}
    for f in fields(lim):
        name = f"limits.{f.name}"
        setattr(lim, f.name, declare(node, name, float(getattr(lim, f.name)), f"gate bound {f.name} "
                                     "(rmfc_ros.core.safety.Limits)", 1e-6, 1e12))
        setters[name] = (lambda k: lambda v: setattr(lim, k, float(v)))(f.name)
    return lim, setters


def field_default(cls, name: str):
    """The default of a dataclass field: the one source a node declares its parameter from."""
    from dataclasses import MISSING, fields
    f = next(f for f in fields(cls) if f.name == name)
    return f.default if f.default is not MISSING else f.default_factory()


def declare_control_params(node) -> None:
    """Declare the controller-side parameters now (a managed node reads them at configure,
    and `ros2 param set` may change them before); a bad value is reported there."""
    try:
        control_options_from_params(node)
    except ValueError as e:
        if not getattr(node, "autostart", True):
            node.get_logger().warn(f"{e} (configure will refuse this)")


def control_options_from_params(node) -> tuple:
    """(ControlOptions, gains, NominalModel) from the controller-side parameters shared by
    the estimator and controller nodes, declared with ControlOptions' defaults."""
    from rmfc_ros.core.control.factory import ControlOptions, controllers, load_gains
    from rmfc_ros.core.model import NominalModel
    from rmfc_ros.core.scenario import load_scenario
    from rmfc_ros.core.validation import ConfigError
    from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, load_vehicle
    c = declare(node, "controller", field_default(ControlOptions, "controller"), "control law",
                choices=tuple(controllers()))
    try:
        chosen = ControlOptions(controller=c)    # its defaults: the gains file's options, else built in
    except ConfigError as e:
        raise ValueError(str(e)) from None
    d = lambda name: getattr(chosen, name)   # noqa: E731
    mode = declare(node, "estimator_mode", "default", "estimator mode; default = the controller's")
    wp = declare(node, "window_position", d("window_position"), "differentiator window, position rows (odd)", 5, 401)
    wa = declare(node, "window_attitude", d("window_attitude"), "differentiator window, attitude rows (odd)", 5, 401)
    ff = declare(node, "feedforward", d("feedforward"), "add chi_r'' to the position law")
    wn = declare(node, "command_filter_wn", d("command_filter_wn"), "reference-angle filter [rad/s], "
                 "0 = differences", 0.0, 1000.0)
    tilt = declare(node, "max_tilt", d("max_tilt"), "tilt limit of eq. 5 [rad]", 0.01, 1.5)
    Ts = declare(node, "period", d("Ts"), "control period [s]", 0.001, 0.1)
    gains_file = declare(node, "gains_file", "", "gains YAML; empty = config/gains/<controller>.yaml")
    scenario = declare(node, "scenario", "basic", "scenario whose model error the controller has")
    vehicle = declare(node, "vehicle", DEFAULT_VEHICLE, "vehicle name or YAML whose nominal model "
                      "the controller has")
    try:
        opts = ControlOptions(controller=c, estimator_mode=mode, window_position=wp,
                              window_attitude=wa, feedforward=ff, command_filter_wn=wn,
                              max_tilt=tilt, Ts=Ts)
        gains = load_gains(c, gains_file or None)
        body = load_vehicle(vehicle)
        design = body.model_params()
        model = NominalModel(load_scenario(scenario).controller_model(design), design, body.actuators())
    except ConfigError as e:
        raise ValueError(str(e)) from None
    return opts, gains, model


def executor_kind(kind: str | None = None) -> str:
    """`kind`, else $RMFC_EXECUTOR, else "events"; ConfigError for anything else."""
    from rmfc_ros.core.validation import ConfigError
    kind = kind or os.environ.get("RMFC_EXECUTOR", "") or "events"
    if kind not in EXECUTORS:
        raise ConfigError(f"executor {kind!r} must be one of {EXECUTORS} (RMFC_EXECUTOR)")
    return kind


def make_executor(context=None, kind: str | None = None):
    """The executor that spins a run's nodes: `kind`, else $RMFC_EXECUTOR, else "events".

    events: rclpy's EventsExecutor (rclpy.experimental, in Jazzy since rclpy 7.1): a C++
      event queue, no wait set rebuilt per callback -- measured 4-5x less executor cost
      per step than single (bench/stack.py). Lockstep results are the same bit for bit.
    single: rclpy.executors.SingleThreadedExecutor, what a plain rclpy.spin() uses.
    An rclpy without the EventsExecutor falls back to single, saying so on stderr.
    """
    import sys
    if executor_kind(kind) == "events":
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:
            print("rmfc_ros: this rclpy has no EventsExecutor; using the SingleThreadedExecutor",
                  file=sys.stderr)
        else:
            return EventsExecutor(context=context)
    from rclpy.executors import SingleThreadedExecutor
    return SingleThreadedExecutor(context=context)


def close_nodes(ex, nodes, context=None) -> None:
    """End a run's nodes so that their endpoints leave the ROS graph now: each node's
    close() (if it has one), the executor's shutdown (it holds their handles in use, so
    destroy_node alone only marks them), destroy_node, the context's shutdown. Without
    the executor's shutdown a run's publishers stayed in the graph until the garbage
    collector found the executor's cycles, and the next plant in the same process saw a
    second /clock or cmd_wrench publisher and refused to fly."""
    import rclpy
    for n in nodes:
        close = getattr(n, "close", None)
        if close:
            close()
    if ex is not None:
        ex.shutdown(timeout_sec=1.0)
    for n in nodes:
        n.destroy_node()
    if context is not None and context.ok():
        rclpy.shutdown(context=context)


@contextmanager
def startup_objects_frozen():
    """For the flight, move everything built so far (modules, nodes, parameters) out of
    the cyclic garbage collector's generations: a full collection in flight then scans
    only what the loop allocates. Measured: a full collection at start-up size pauses
    15-20 ms, which in realtime mode is a missed 10 ms period. Unfrozen afterwards, so
    that many runs in one process (tests, rmfc table workers) free their nodes' cycles."""
    gc.collect()
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


# After a node's own close() (bag closed, timing written) the middleware's teardown gets
# this long [s]; Fast DDS was seen to spin in rmw_destroy_node for over 40 s after a
# peer vanished, so a node that must exit does so without it (README "Shutdown").
TEARDOWN_TIMEOUT = 0.4


def _bounded_teardown(ex, node, rc: int, name: str) -> None:
    """close() the node, then shut the middleware down within TEARDOWN_TIMEOUT or _exit(rc)."""
    import sys
    import threading

    import rclpy
    close = getattr(node, "close", None) if node is not None else None
    if close:
        close()       # what must not be lost is written before anything can stall

    def stalled():
        print(f"{name}: the middleware's teardown took over {TEARDOWN_TIMEOUT} s; exiting without it",
              file=sys.stderr, flush=True)
        os._exit(rc)

    t = threading.Timer(TEARDOWN_TIMEOUT, stalled)
    t.daemon = True
    t.start()
    if ex is not None:
        ex.shutdown(timeout_sec=TEARDOWN_TIMEOUT)
    if node is not None:
        node.destroy_node()
    if rclpy.ok():
        rclpy.shutdown()
    t.cancel()


def run_node(cls, args=None):
    """main() of a node: init, spin, destroy, shutdown; a bad parameter exits 2 in one line.
    A node with a `done` attribute (the plant at the end of its flight) ends the spin.
    SIGINT or SIGTERM (rclpy's handlers) end it the same way, within TEARDOWN_TIMEOUT of
    its close()."""
    import sys

    import rclpy
    from rclpy.executors import ExternalShutdownException
    default_environment()
    try:
        rclpy.init(args=args)
    except Exception as e:  # a malformed --ros-args: rcl's message, no traceback
        print(f"{cls.__name__}: error: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    node = ex = None
    rc = 0
    try:
        kind = executor_kind()   # refused before the node exists (a recorder makes its bag)
        node = cls()
        ex = make_executor(kind=kind)
        ex.add_node(node)
        with startup_objects_frozen():
            while rclpy.ok() and not getattr(node, "done", False):
                ex.spin_once(timeout_sec=0.1)
        if getattr(node, "failed", None):
            print(f"{cls.__name__}: error: {node.failed}", file=sys.stderr)
            rc = 1
    except ValueError as e:
        print(f"{cls.__name__}: error: {e}", file=sys.stderr)
        rc = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        try:
            _bounded_teardown(ex, node, rc, cls.__name__)
        except (KeyboardInterrupt, ExternalShutdownException):
            os._exit(rc)        # a second Ctrl-C during the teardown: out now
    return rc
