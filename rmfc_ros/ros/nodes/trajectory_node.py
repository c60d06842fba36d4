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
"""trajectory_node: publishes the reference of `trajectory` (a registered kind, a preset,
or a YAML / CSV file; default the paper's eq. 36 square) for every /clock tick it takes:
newer than the last and at most one period past it (sim_clock.py; a replayed or second
clock running behind, or one tick far ahead, is refused), and
once, for late joiners too, the whole reference as a nav_msgs/Path (reference_path) for
RViz and Foxglove."""
from __future__ import annotations

from nav_msgs.msg import Path
from rclpy.node import Node
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros.core.safety import check_reference
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, load_trajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.health import Health, stop_with_plant
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import (
    END_PARAMS,
    FRAME_PARAMS,
    LIMIT_PARAMS,
    REALTIME_PARAMS,
    Param,
    declare,
    frames_from_params,
    limits_from_params,
    live_parameters,
)
from rmfc_ros.ros.qos import HEALTH_QOS, LOOP_QOS
from rmfc_ros.ros.sim_clock import SimClock

PARAMS = (Param("trajectory", DEFAULT_TRAJECTORY, "trajectory kind, preset, or YAML/CSV file"),
          Param("period", 0.01, "the flight's control period [s]: a /clock tick further past the last one is "
                "refused", (0.001, 0.1)),
          *FRAME_PARAMS, *END_PARAMS, *LIMIT_PARAMS, *REALTIME_PARAMS)


class TrajectoryNode(Node):
    def __init__(self, **kw):
        super().__init__("trajectory_node", **kw)
        name, period = declare(self, PARAMS[0]), declare(self, PARAMS[1])
        self.limits, setters = limits_from_params(self)
        self.frames = frames_from_params(self)
        stop_with_plant(self, declare(self, END_PARAMS[0]))
        live_parameters(self, PARAMS, setters)
        try:
            self.traj = load_trajectory(name)
        except ConfigError as e:
            raise ValueError(str(e)) from None
        self.health = Health(self, required={"/clock": 1})
        self.pub = self.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
        self.msg = MultiDOFJointTrajectory()   # refilled every tick (messages.py)
        self.clock = SimClock(self, M.step_ns(1, period), self.health, on_tick=self.on_tick)
        self.health.stamp = self.clock.now_ns
        # transient local: a viewer started after this node still gets it
        self.path_pub = self.create_publisher(Path, "reference_path", HEALTH_QOS)
        self.path_pub.publish(M.path_msg([self.traj.sample(t) for t in M.path_times(self.traj.duration)],
                                         self.frames))

    def on_tick(self, ns: int) -> None:
        """A /clock tick [ns] the gate took (sim_clock.py): its reference."""
        ref = self.traj.sample(ns * 1e-9)
        why = check_reference(ref.position, self.limits)
        if why:
            self.health.no_answer(ns, f"its reference: {why}", law=False)
            self.health.refuse("reference (own output)", why)
            return
        self.pub.publish(M.reference_msg(ref, ns, out=self.msg, frames=self.frames))


def main(args=None):
    return run_node(TrajectoryNode, args)
