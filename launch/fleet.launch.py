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
"""Several vehicles on one domain and one clock, each in its namespace uavK.

    ros2 launch rmfc_ros fleet.launch.py n:=3 scenario:=wind controller:=rmfc [bag:=DIR]
    ros2 launch rmfc_ros fleet.launch.py fleet:=mixed [bag:=DIR]    # config/fleets/mixed.yaml

The first vehicle's plant publishes /clock and keeps the others in step (lockstep); each
vehicle has its own nodes, reference, frame ids (uavK/odom, uavK/base_link) and bag
DIR/uavK, which scores as that flight alone would. A fleet file (stack.launching.fleet_file)
gives each vehicle its own vehicle, controller, trajectory and initial position.
"""
from launch.actions import OpaqueFunction

from launch import LaunchDescription
from rmfc_ros.experiments.score import report_lines
from rmfc_ros.stack.launching import fleet_arguments, fleet_nodes


def generate_launch_description():
    # the scores of its bags are printed at the end: report_lines, a layer above stack
    return LaunchDescription([*fleet_arguments(),
                              OpaqueFunction(function=fleet_nodes, kwargs={"report": report_lines})])
