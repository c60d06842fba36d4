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
"""The ROS 2 runtime, one module a concern: qos (topics and profiles), params (the
declarative parameter specs), lifetime (executors, main, teardown), health (diagnostics
and link state), messages and inputs (conversion and gates), source_lock (one publisher
per topic), lifecycle (managed nodes), replay. The nodes are in rmfc_ros.ros.nodes and
sim_node. Importing this package alone does not import rclpy (the CLI reads EXECUTORS
and sets the environment without it)."""
import os

EXECUTORS = ("events", "single")
# set by a command that starts node processes (stack.processes): its pid, so that each node
# dies with it (lifetime.run_node: PR_SET_PDEATHSIG)
PARENT_PID = "RMFC_PARENT_PID"


def default_environment() -> None:
    """DDS stays on this machine unless the user says otherwise."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


class Terminated(KeyboardInterrupt):
    """SIGTERM (what `timeout`, a CI runner or a process manager sends), raised where a
    command takes its signals: like Ctrl-C the run ends as interrupted, its bag closed,
    its node processes ended; the command exits 143 (128 + SIGTERM)."""
