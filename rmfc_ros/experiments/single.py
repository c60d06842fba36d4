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
"""One flight headless, `rmfc run --headless`: the core loop, no ROS (experiments.ros_route
flies it through the nodes)."""
from __future__ import annotations

import time

from rmfc_ros.core.flight import Flight
from rmfc_ros.experiments.closed_loop import fly
from rmfc_ros.experiments.paper import paper_value, papers_flight


def headless_run(flight: Flight, gains=None) -> dict:
    """ise, isci, diverged, t_end, wall_s and the paper's values (where Table 3 has the
    cell: the square on the AR.Drone)."""
    t0 = time.perf_counter()
    log = fly(flight, gains)
    papers = papers_flight(flight.vehicle, flight.trajectory, flight.seconds)
    p_ise, p_isci = paper_value(flight.scenario, flight.controller) if papers else (None, None)
    return {"ise": log.ise(), "isci": log.isci(), "diverged": log.diverged, "t_end": float(log.t[-1]),
            "wall_s": time.perf_counter() - t0, "paper_ise": p_ise, "paper_isci": p_isci}
