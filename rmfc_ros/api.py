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
"""The headless core as a Python API: describe a flight, fly it, read its log and metrics;
fly many at once; score a bag the ROS nodes recorded. No rclpy, no matplotlib: what the
nodes install is enough.

    from rmfc_ros.api import Flight, fly

    log = fly(Flight(scenario="wind", controller="rmfc"))   # the paper's eq. 38 gust, 40 s square
    log.ise(), log.isci()          # Table 3's metrics: ISE [m^2 s] (eq. 39), ISCI [N^2 s] (eq. 40)
    log.t                          # (n,) sim time [s], 100 Hz
    log.q_true, log.q_ref          # (n, 6) x, y, z [m], phi, theta, psi [rad]: flown and reference
    log.cmd                        # (n, 4) u1 [N], u2..u4 [N m]
    log.estimate, log.true_disturbance   # (n, 6) dF^ and the applied dF [m/s^2, rad/s^2]
    log.diverged                   # True if it stopped early (50 m of position error)

    out = fly_batch([Flight("payload", "bs", draws={"mass_factor": m}) for m in (0.9, 1.0, 1.1)])
    out.ise, out.isci, out.diverged          # (N,) each; vehicle i equals fly() of flight i to 1e-9

    score_bag("bags/first")        # {"ise", "isci", "samples", "complete", ...} from a recorded bag

Every name a Flight takes comes from a registry: controllers(), available_scenarios(),
available_trajectories(), available_vehicles() (or a YAML/CSV path). A bad value raises
ConfigError with a one-line message. examples/ uses this module and the tests run it.
"""
from rmfc_ros.core.control.factory import controllers
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.scenario import available_scenarios
from rmfc_ros.core.trajectories import available_trajectories
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import available_vehicles
from rmfc_ros.experiments.batch import BatchResult, fly_batch
from rmfc_ros.experiments.closed_loop import RunLog, fly
from rmfc_ros.experiments.score import score_bag, score_vehicles

__all__ = ["BatchResult", "ConfigError", "Flight", "RunLog", "available_scenarios", "available_trajectories",
           "available_vehicles", "controllers", "fly", "fly_batch", "score_bag", "score_vehicles"]
