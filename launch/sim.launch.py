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
"""One flight: the five rmfc_ros nodes with consistent parameters, ending with the plant.

    ros2 launch rmfc_ros sim.launch.py scenario:=wind controller:=rmfc [mode:=realtime]
        [bag:=DIR] [duration:=S] [namespace:=uav1] [trajectory:=T] [vehicle:=V] [record:=false]

The parameters are rmfc_ros.stack.params.node_params's, the ones `rmfc run --processes`
gives. The recorder closes its bag once the plant's samples are in (stop_with_plant);
the launch ends when it has: its last line is the bag's score (`rmfc score`'s line), and
its exit code is the score's (0 only for a complete flight its law did not lose). A bad
argument: one line, exit 2, before any node starts.
"""
from launch.actions import OpaqueFunction

from launch import LaunchDescription
from rmfc_ros.experiments.score import report_lines
from rmfc_ros.stack.launching import flight_arguments, flight_nodes


def generate_launch_description():
    # the scores of its bags are printed at the end: report_lines, a layer above stack
    return LaunchDescription([*flight_arguments(),
                              OpaqueFunction(function=flight_nodes, kwargs={"report": report_lines})])
