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
"""What the launch files (launch/*.launch.py) start: the nodes of a flight with the
parameters of rmfc_ros.stack.params.node_params, as launch_ros actions.

A flight ends when its recorder has closed the bag (stop_with_plant: after the plant's
last sample), or with its plant under record:=false; the launch then prints each bag's
ISE and ISCI as `rmfc score` does. A plant that reports a failed run, or a recorder that
could not record it all, makes `ros2 launch` exit 1. A user mistake in the arguments (a
name, a number, a bag path in use) is one line and exit 2 before any node starts.
"""
from __future__ import annotations

import atexit
import os
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import launch.logging
from launch.actions import DeclareLaunchArgument, EmitEvent, LogInfo, OpaqueFunction, RegisterEventHandler, TimerAction
from launch.event_handlers import OnProcessExit, OnProcessStart
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import LifecycleNode, Node
from launch_ros.ros_adapters import get_ros_node
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState

from rmfc_ros.bag.mcap_io import check_new_bag
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import EXTERNAL_WAIT
from rmfc_ros.core.flight_args import FLIGHT_DEFAULTS as D
from rmfc_ros.core.flight_args import FLIGHT_HELP as H
from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.stack.params import checked_params_files, node_params

# launch argument -> (default, description): every Flight field with a help is one, with
# its default and help (FLIGHT_DEFAULTS, FLIGHT_HELP) as strings; then the launch's own
ARGUMENTS = {
    **{k: (str(D[k]).lower() if isinstance(D[k], bool) else str(D[k]), H[k]) for k in H},
    "bag": ("", "output bag directory (absent or empty); empty = bags/<scenario>-<controller>-<time>"),
    "record": ("true", "record the flight into its bag; false: no recorder, no bag"),
    "namespace": ("", "vehicle namespace, e.g. uav1"),
    "params_file": ("", "a ROS params file every node reads after the flight's parameters (keys /** or "
                    "/<namespace>/<node>)"),
    "managed": ("true", "controller and estimator as lifecycle nodes that this launch configures and "
                "activates; false: they start themselves (autostart)"),
}
MANAGED = ("controller_node", "estimator_node")
# [s] a lifecycle service call unanswered this long is asked again (after re-reading the
# node's state): Fast DDS drops a service response whose client reader has not matched
# within its 100 ms max_blocking_time (ros2/rmw_fastrtps#706), which on a busy machine
# left a fleet's controller inactive until the plant's start timeout
CALL_WAIT = 2.0
# [s] after the plants and recorders have ended, how long the other nodes have to end by
# themselves (stop_with_plant) before the launch signals them
END_WAIT = 5.0
BRING_UP = {"unconfigured": Transition.TRANSITION_CONFIGURE, "inactive": Transition.TRANSITION_ACTIVATE}


@dataclass
class Ending:
    """How a launch ends, shared by a fleet's flights: once every flight's `enders` (its
    plant, and its recorder if recorded) have exited, whatever their exit codes, the bags
    are scored (report: bag -> [(line, counts)]); once all their `nodes` have (each ends
    by itself with its plant: stop_with_plant), the launch shuts down with nothing left to
    signal, or END_WAIT s after the enders at the latest. The score lines are the launch's
    last lines and its exit code is theirs (verdict)."""

    vehicles: int = 1
    report: object = None
    enders: set = field(default_factory=set)
    nodes: set = field(default_factory=set)
    exits: dict = field(default_factory=dict)
    bags: list = field(default_factory=list)
    announced: bool = False
    shut: bool = False

    def exited(self, node: str, returncode: int, bag) -> list | None:
        """The actions once `node` (with its namespace) has exited."""
        self.exits[node] = returncode
        done = []
        if not self.announced and self.enders <= set(self.exits):
            self.announced = True
            lines = self._scores()
            verdict(lines)
            how = "complete" if all(ok for _, ok in lines) else "failed"
            what = f"fleet of {self.vehicles} {how}" if self.vehicles > 1 else \
                f"flight {how}: {bag}" if bag else f"flight {how} (not recorded)"
            done += [LogInfo(msg=what + " (the score follows at the end)"),
                     TimerAction(period=END_WAIT, actions=[self.shutdown("nodes left after the flight")])]
        if self.nodes <= set(self.exits):
            done.append(self.shutdown("every node of the flight has ended"))
        return done or None

    def _scores(self) -> list[tuple[str, bool]]:
        """(line, counts) of each vehicle: its score, or why it has none; a plant or recorder
        that exited non-zero never counts, whatever its bag says."""
        failed = [f"{n} exited {rc}" for n, rc in sorted(self.exits.items()) if n in self.enders and rc != 0]
        lines = []
        for bag in self.bags:
            try:
                lines += self.report(bag) if self.report else [(f"flight ended: {bag}", True)]
            except ConfigError as e:
                lines.append((f"{bag}: not scored ({e})", False))
        if not self.bags:
            lines.append(("flight ended (not recorded)", True))
        if failed:
            lines = [(line, False) for line, _ in lines] + [(f"the run failed: {', '.join(failed)}", False)]
        return lines

    def shutdown(self, reason: str) -> OpaqueFunction:
        """A Shutdown, once, and none if the launch is shutting down already (a Ctrl-C):
        the timer's and the last node's may both come, and a second one fails the launch
        ("Cannot shutdown a ROS adapter that is not running")."""
        def once(context):
            if self.shut or context.is_shutdown:
                return None
            self.shut = True
            return [EmitEvent(event=Shutdown(reason=reason))]
        return OpaqueFunction(function=once)


def verdict(lines: list[tuple[str, bool]]) -> None:
    """Print the score lines when `ros2 launch` exits, as its last output, and exit 1
    unless every one counts. launch's LaunchService returns 0 or, for an exception in
    launch, 1 with "Caught exception in launch" as its last line (what a failed flight
    used to end with, followed by a second shutdown's "Cannot shutdown a ROS adapter that
    is not running"); it has no way to end with a code of the launch file's. So the lines
    go out at interpreter exit (atexit), after launch has shut every process down, and a
    failed flight's exit is 1 from there."""
    def at_exit() -> None:
        for line, _ in lines:
            print(line, flush=True)
        if not all(ok for _, ok in lines):
            sys.stderr.flush()
            os._exit(1)
    atexit.register(at_exit)


def flight_arguments() -> list:
    return [DeclareLaunchArgument(k, default_value=d, description=h) for k, (d, h) in ARGUMENTS.items()]


def _values(context, without=()) -> dict:
    """The ARGUMENTS' values as strings; those in `without` empty (a fleet sets them)."""
    return {k: "" if k in without else LaunchConfiguration(k).perform(context) for k in ARGUMENTS}


def _number(v: dict, name: str, kind):
    try:
        return kind(v[name])
    except ValueError:
        raise ConfigError(f"{name}:={v[name]} is not {'an integer' if kind is int else 'a number'}") from None


def _flag(v: dict, name: str) -> bool:
    value = v[name].lower()
    if value not in ("true", "false", "1", "0", "yes", "no"):
        raise ConfigError(f"{name}:={v[name]} must be true or false")
    return value in ("true", "1", "yes")


def flight_of(v: dict) -> Flight:
    """The Flight of the ARGUMENTS' values (strings); a bad one is a ConfigError."""
    def value(name):
        kind = type(D[name])
        return _flag(v, name) if kind is bool else _number(v, name, kind) if kind in (int, float) else v[name]
    return Flight(**{name: value(name) for name in H})


def checked(build):
    """An OpaqueFunction body whose user mistakes (ConfigError) end the launch before any
    node starts, in one line with exit 2 as every rmfc_ros command does: launch turns any
    exception into "Caught exception in launch" and exit 1 (LaunchService.run), and nothing
    is running yet that an immediate exit could leave behind."""
    def run(context, *args, **kwargs):
        try:
            return build(context, **kwargs)
        except ConfigError as e:
            print(f"ros2 launch rmfc_ros: error: {e}", file=sys.stderr, flush=True)
            os._exit(2)
    return run


def flight_actions(v: dict, fleet: dict | None = None, ending: Ending | None = None, view: dict | None = None,
                   vehicles: int = 1, report=None) -> list:
    """launch_ros Nodes of one flight (v: the ARGUMENTS' values as strings) and the event
    handlers that end it (`ending`, shared by a fleet's flights; else one of `vehicles`
    and `report`, see Ending). fleet: the plant's fleet parameters; view: viz_node's
    placement (world_frame, origin.*)."""
    recorded = _flag(v, "record")
    bag = (v["bag"] or f"bags/{v['scenario']}-{v['controller']}-{time.strftime('%Y%m%d-%H%M%S')}") \
        if recorded else None
    if recorded:
        check_new_bag(bag)
    prefix = f"{v['namespace'].strip('/')}/" if fleet is not None else ""
    flight = flight_of(v)
    specs = node_params(flight, bag, frame_prefix=prefix, fleet=fleet)
    files = checked_params_files([v["params_file"]] if v["params_file"] else [])
    ns = v["namespace"]
    managed = _flag(v, "managed")
    nodes, driving = {}, []
    for name, params in specs:
        if name != "plant_node":
            params = {**params, "stop_with_plant": True}      # every node ends with its plant
        if name == "viz_node" and view:
            params = {**params, **view}
        kw = dict(package="rmfc_ros", executable=name, name=name, namespace=ns, output="screen",
                  sigterm_timeout="3", sigkill_timeout="2")
        if managed and name in MANAGED:
            nodes[name] = LifecycleNode(parameters=[{**params, "autostart": False}, *files], **kw)
            driving += _drive(nodes[name])
        else:
            nodes[name] = Node(parameters=[params, *files], **kw)
    where = f"{ns}/" if ns else ""
    ending = Ending(vehicles, report) if ending is None else ending
    ending.enders |= {where + n for n in (("plant_node", "recorder_node") if recorded else ("plant_node",))}
    ending.nodes |= {where + n for n in nodes}
    ending.bags += [bag] if recorded else []
    handlers = [RegisterEventHandler(OnProcessExit(
        target_action=node, on_exit=lambda event, _, name=where + name: ending.exited(name, event.returncode, bag)))
        for name, node in nodes.items()]
    told = [LogInfo(msg=f"waiting up to {EXTERNAL_WAIT:g} s for your controller in namespace '{ns or '/'}': one "
                    "node subscribing odom and reference, publishing cmd_wrench stamped with each odom's stamp "
                    "(docs/controller-contract.md)")] if flight.external else []
    return [*told, *nodes.values(), *driving, *handlers]


def _drive(node) -> list:
    """Bring a LifecycleNode up (configure, then activate) once its process is up."""
    def start(context):
        ros, name = get_ros_node(context), node.node_name
        clients = (ros.create_client(GetState, f"{name}/get_state"),
                   ros.create_client(ChangeState, f"{name}/change_state"))
        context.add_completion_future(context.asyncio_loop.run_in_executor(None, _bring_up, name, *clients,
                                                                           context))
    return [RegisterEventHandler(OnProcessStart(target_action=node, on_start=[OpaqueFunction(function=start)]))]


def _bring_up(name: str, get_state, change_state, context) -> None:
    """Read the node's state and ask for the next transition, until it is active; a call
    unanswered within CALL_WAIT s is asked again, and a refused transition (a bad
    parameter) is logged once and left to the plant's start gate, which names the node. A
    node gone before it came up leaves the call waiting until the launch shuts down, whose
    ROS node then goes under it ("cannot use Destroyable because destruction was
    requested", an exception in launch): that ending is quiet."""
    try:
        _bring_up_until_active(name, get_state, change_state, context)
    except Exception:   # noqa: BLE001 -- the launch's ROS node destroyed under a call at shutdown
        if not context.is_shutdown:
            raise


def _bring_up_until_active(name: str, get_state, change_state, context) -> None:
    log = launch.logging.get_logger("rmfc_ros.launch")
    while not context.is_shutdown:
        got = _call(get_state, GetState.Request(), context)
        if got is None:
            continue
        label = got.current_state.label
        if label == "active" or label == "finalized":
            return
        if label not in BRING_UP:         # a transition under way: read again
            time.sleep(0.05)
            continue
        request = ChangeState.Request()
        request.transition.id = BRING_UP[label]
        done = _call(change_state, request, context)
        if done is not None and not done.success:
            log.error(f"{name} refused to leave {label}; see its log")
            return


def _call(client, request, context):
    """The response to one call, or None if none came within CALL_WAIT s or at shutdown."""
    while not client.wait_for_service(timeout_sec=1.0):
        if context.is_shutdown:
            return None
    answered = threading.Event()
    future = client.call_async(request)
    future.add_done_callback(lambda _: answered.set())
    if not answered.wait(CALL_WAIT) or future.exception() is not None:
        client.remove_pending_request(future)
        return None
    return future.result()


@checked
def flight_nodes(context, report=None) -> list:
    """OpaqueFunction of sim.launch.py; report as flight_actions's."""
    return flight_actions(_values(context), report=report)


def fleet_arguments() -> list:
    return [DeclareLaunchArgument("n", default_value="3", description="vehicles, namespaces uav1..uavN "
                                  "(without fleet:=)"),
            DeclareLaunchArgument("fleet", default_value="", description="a fleet file (config/fleets): each "
                                  "vehicle's name, vehicle, controller, trajectory, initial position"),
            *(a for a in flight_arguments() if a.name not in ("namespace",))]


# what a fleet file may set per vehicle (the rest is the launch's arguments, shared)
FLEET_KEYS = ("vehicle", "controller", "trajectory", "scenario", "gains_file", "noise_seed", "initial_position",
              "enabled")
WORLD_FRAME = "world"


def fleet_file(path: str, v: dict) -> list[tuple[str, dict, dict]]:
    """(namespace, ARGUMENTS values, viz_node placement) of each enabled vehicle of a fleet
    file (a path, or a name in config/fleets), in file order, as Crazyswarm2's
    crazyflies.yaml lists its robots:

        world_frame: world                  # optional, the frame the vehicles are placed in
        vehicles:
          uav1: {vehicle: ardrone, controller: rmfc, trajectory: square, initial_position: [0, 0, 0]}
          uav2: {vehicle: crazyflie, controller: indi, trajectory: figure8, enabled: false}

    initial_position [m] is where the vehicle's odom frame starts in world_frame (viz_node
    publishes it on /tf_static); each vehicle flies its trajectory in its own odom frame.
    Every vehicle flies one duration: the launch's, else the longest trajectory's (each
    trajectory is defined past its end). A mistake is a ConfigError naming the file."""
    if Path(path).suffix not in (".yaml", ".yml"):
        path = str(config_dir() / "fleets" / f"{path}.yaml")       # a name: config/fleets/<name>.yaml
    doc = read_mapping(Path(path), "fleet file")
    if set(doc) - {"vehicles", "world_frame"}:
        raise ConfigError(f"fleet file {path}: unknown key {sorted(set(doc) - {'vehicles', 'world_frame'})[0]!r}")
    if not isinstance(doc.get("vehicles"), dict) or not doc["vehicles"]:
        raise ConfigError(f"fleet file {path}: expected a mapping 'vehicles:' of names to vehicles")
    world = str(doc.get("world_frame", WORLD_FRAME))
    out, seconds = [], []
    for name, spec in doc["vehicles"].items():
        spec = {} if spec is None else spec
        where = f"fleet file {path}, vehicle {name}"
        if not isinstance(spec, dict) or not str(name).replace("_", "").isalnum() or str(name)[0].isdigit():
            raise ConfigError(f"{where}: a vehicle is a name (letters, digits, _) mapped to its keys")
        bad = sorted(set(spec) - set(FLEET_KEYS))
        if bad:
            raise ConfigError(f"{where}: unknown key {bad[0]!r}; expected one of {list(FLEET_KEYS)}")
        if not spec.get("enabled", True):
            continue
        origin = spec.get("initial_position", [0.0, 0.0, 0.0])
        if not (isinstance(origin, list) and len(origin) == 3 and all(isinstance(c, (int, float)) for c in origin)):
            raise ConfigError(f"{where}: initial_position must be [x, y, z] in metres, got {origin!r}")
        values = {**v, **{k: str(spec[k]) for k in FLEET_KEYS[:6] if k in spec}, "namespace": str(name)}
        try:
            seconds.append(flight_of(values).seconds)     # checked, and its duration kept
        except ConfigError as e:
            raise ConfigError(f"{where}: {e}") from None
        placed = {f"origin.{axis}": float(c) for axis, c in zip("xyz", origin)}
        out.append((str(name), values, {"world_frame": world, **placed}))
    if not out:
        raise ConfigError(f"fleet file {path}: no vehicle is enabled")
    if _number(v, "duration", float) == 0.0:
        longest = max(seconds)
        out = [(name, {**values, "duration": repr(longest)}, view) for name, values, view in out]
    return out


@checked
def fleet_nodes(context, report=None) -> list:
    """OpaqueFunction of fleet.launch.py: the vehicles of `fleet:=FILE` (fleet_file), or n
    alike in namespaces uav1..uavn, on one clock (the first one's plant leads, plant_node's
    fleet), each with its own bag <bag>/<name> and frame ids <name>/odom, <name>/base_link."""
    v = _values(context, without=("namespace",))
    path = LaunchConfiguration("fleet").perform(context)
    if path:
        members = fleet_file(path, v)
    else:
        n = _number({"n": LaunchConfiguration("n").perform(context)}, "n", int)
        if not 1 <= n <= 50:
            raise ConfigError(f"n:={n}: a fleet has 1 to 50 vehicles")
        # each odom frame at the origin of world: the fleet views' fixed frame (stack.views)
        members = [(f"uav{k}", {**v, "namespace": f"uav{k}"}, {"world_frame": WORLD_FRAME}) for k in range(1, n + 1)]
    root = v["bag"] or f"bags/fleet-{v['scenario']}-{v['controller']}-{time.strftime('%Y%m%d-%H%M%S')}"
    ending, actions = Ending(len(members), report), []
    for k, (name, values, view) in enumerate(members):
        role = ({"fleet": ",".join(f"/{other}" for other, _, _ in members[1:])} if k == 0 else {"clock": "follow"})
        actions += flight_actions({**values, "bag": f"{root}/{name}"}, fleet=role, ending=ending, view=view)
    return actions
