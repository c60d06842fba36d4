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
last sample); a plant that reports a failed run makes `ros2 launch` exit non-zero.
"""
from __future__ import annotations

import time

from launch.actions import DeclareLaunchArgument, EmitEvent, LogInfo, RegisterEventHandler
from launch.event_handlers import OnProcessExit, OnProcessStart
from launch.events import Shutdown, matches_action
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import LifecycleNode, Node
from launch_ros.event_handlers import OnStateTransition
from launch_ros.events.lifecycle import ChangeState
from lifecycle_msgs.msg import Transition

from rmfc_ros.core.control.factory import DEFAULT_CONTROLLER
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE
from rmfc_ros.stack.params import node_params

# launch argument -> (default, description)
ARGUMENTS = {
    "scenario": ("basic", "scenario name or YAML (config/scenarios)"),
    "controller": (DEFAULT_CONTROLLER, "control law (rmfc list controllers)"),
    "mode": ("lockstep", "lockstep (every sample waits for its command) or realtime (100 Hz wall timer)"),
    "bag": ("", "output bag directory; empty = bags/<scenario>-<controller>-<time>"),
    "duration": ("0.0", "flight time [s]; 0 = the trajectory's"),
    "namespace": ("", "vehicle namespace, e.g. uav1"),
    "trajectory": (DEFAULT_TRAJECTORY, "trajectory name or file (config/trajectories)"),
    "vehicle": (DEFAULT_VEHICLE, "vehicle name or YAML (config/vehicles)"),
    "gains_file": ("", "gains YAML; empty = config/gains/<controller>.yaml"),
    "noise_seed": ("-1", "noise seed; -1 = the scenario's"),
    "viz": ("true", "with viz_node: /tf, paths, markers, tracking_error"),
    "managed": ("true", "controller and estimator as lifecycle nodes that this launch configures and "
                "activates; false: they start themselves (autostart)"),
}
MANAGED = ("controller_node", "estimator_node")


class FlightFailed(RuntimeError):
    """The plant ended the run as failed: `ros2 launch` reports it and exits 1."""


def flight_arguments() -> list:
    return [DeclareLaunchArgument(k, default_value=d, description=h) for k, (d, h) in ARGUMENTS.items()]


def _values(context, without=()) -> dict:
    """The ARGUMENTS' values as strings; those in `without` empty (a fleet sets them)."""
    return {k: "" if k in without else LaunchConfiguration(k).perform(context) for k in ARGUMENTS}


def flight_of(v: dict) -> Flight:
    """The Flight of the ARGUMENTS' values (strings); a bad one is a ConfigError."""
    return Flight(scenario=v["scenario"], controller=v["controller"], vehicle=v["vehicle"],
                  trajectory=v["trajectory"], duration=float(v["duration"]), noise_seed=int(v["noise_seed"]),
                  gains_file=v["gains_file"], mode=v["mode"], viz=v["viz"].lower() in ("true", "1", "yes"))


def flight_actions(v: dict, shutdown_when_done: bool = True, fleet: dict | None = None, ended: dict | None = None,
                   vehicles: int = 1) -> list:
    """launch_ros Nodes of one flight (v: the ARGUMENTS' values as strings) and the event
    handlers that end it: a shutdown once `vehicles` plants and recorders have exited
    (`ended`, shared by a fleet's flights). fleet: the plant's fleet parameters."""
    bag = v["bag"] or f"bags/{v['scenario']}-{v['controller']}-{time.strftime('%Y%m%d-%H%M%S')}"
    prefix = f"{v['namespace'].strip('/')}/" if fleet is not None else ""
    specs = node_params(flight_of(v), bag, frame_prefix=prefix, fleet=fleet)
    ns = v["namespace"]
    managed = v["managed"].lower() in ("true", "1", "yes")
    nodes, driving = {}, []
    for name, params in specs:
        if name == "recorder_node":
            params = {**params, "stop_with_plant": True}
        kw = dict(package="rmfc_ros", executable=name, name=name, namespace=ns, output="screen",
                  sigterm_timeout="3", sigkill_timeout="2")
        if managed and name in MANAGED:
            nodes[name] = LifecycleNode(parameters=[{**params, "autostart": False}], **kw)
            driving += _drive(nodes[name])
        else:
            nodes[name] = Node(parameters=[params], **kw)
    where = f"{ns}/" if ns else ""
    ended = {} if ended is None else ended

    def on_exit(name):
        def cb(event, context):
            ended[where + name] = event.returncode
            if name == "plant_node" and event.returncode != 0:
                raise FlightFailed(f"{where}plant_node ended the run as failed (exit {event.returncode}); "
                                   f"{bag} holds what was recorded")
            if len(ended) < 2 * vehicles:
                return None
            done = [LogInfo(msg=f"flight complete: {bag}" if vehicles == 1 else f"fleet of {vehicles} complete")]
            if shutdown_when_done:
                done.append(EmitEvent(event=Shutdown(reason="every recorder closed its bag")))
            return done
        return cb

    handlers = [RegisterEventHandler(OnProcessExit(target_action=nodes[n], on_exit=on_exit(n)))
                for n in ("plant_node", "recorder_node")]
    return [*nodes.values(), *driving, *handlers]


def _drive(node) -> list:
    """configure once the process is up, activate once inactive (launch_ros lifecycle events)."""
    def change(t):
        return EmitEvent(event=ChangeState(lifecycle_node_matcher=matches_action(node), transition_id=t))
    configure = change(Transition.TRANSITION_CONFIGURE)
    return [RegisterEventHandler(OnProcessStart(target_action=node, on_start=[configure])),
            RegisterEventHandler(OnStateTransition(target_lifecycle_node=node, start_state="configuring",
                                                   goal_state="inactive",
                                                   entities=[change(Transition.TRANSITION_ACTIVATE)]))]


def flight_nodes(context, *args, **kwargs) -> list:
    """OpaqueFunction of sim.launch.py."""
    return flight_actions(_values(context))


def fleet_arguments() -> list:
    return [DeclareLaunchArgument("n", default_value="3", description="vehicles, namespaces uav1..uavN"),
            *(a for a in flight_arguments() if a.name not in ("namespace",))]


def fleet_nodes(context, *args, **kwargs) -> list:
    """OpaqueFunction of fleet.launch.py: n flights in namespaces uav1..uavn on one clock
    (uav1's plant leads, plant_node's fleet), each with its own bag <bag>/uavK and frame
    ids uavK/odom, uavK/base_link."""
    n = int(LaunchConfiguration("n").perform(context))
    if not 1 <= n <= 50:
        raise ValueError(f"n:={n}: a fleet has 1 to 50 vehicles")
    v = _values(context, without=("namespace",))
    root = v["bag"] or f"bags/fleet-{v['scenario']}-{v['controller']}-{time.strftime('%Y%m%d-%H%M%S')}"
    ended, actions = {}, []
    for k in range(1, n + 1):
        role = ({"fleet": ",".join(f"/uav{j}" for j in range(2, n + 1))} if k == 1 else {"clock": "follow"})
        actions += flight_actions({**v, "namespace": f"uav{k}", "bag": f"{root}/uav{k}"}, fleet=role,
                                  ended=ended, vehicles=n)
    return actions
