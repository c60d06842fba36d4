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
"""The paper's Table 3 (ISE [m^2 s], ISCI [N^2 s]) for side-by-side reports."""
from functools import lru_cache

from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, load_trajectory
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE

TABLE3 = {
    "basic":       {"bs": (0.152, 716.031), "mfc": (0.0884, 729.3093), "rmfc": (0.0425, 719.76)},
    "uncertainty": {"bs": (0.251, 713.141), "mfc": (0.0955, 749.1154), "rmfc": (0.0446, 721.9139)},
    "payload":     {"bs": (0.767, 1612.613), "mfc": (0.0968, 2924.0), "rmfc": (0.0451, 2881.5)},
    "noise":       {"bs": (0.47, 719.277), "mfc": (0.0950, 729.1249), "rmfc": (0.0575, 719.8055)},
    "wind":        {"bs": (0.28, 675.040), "mfc": (0.0884, 688.0810), "rmfc": (0.0425, 678.4928)},
}
PAPER_SCENARIOS = tuple(TABLE3)   # the five scenarios of the paper's text
# payload100 (mass x 2) is what Table 3's MFC/R-MFC payload ISCI imply (docs/paper/READING.md).
TABLE3["payload100"] = TABLE3["payload"]


def paper_value(scenario: str, controller: str) -> tuple[float | None, float | None]:
    """(ISE, ISCI) of Table 3, or (None, None) where the paper has no such cell."""
    return TABLE3.get(scenario, {}).get(controller, (None, None))


def papers_flight(vehicle: str, trajectory: str, seconds: float) -> bool:
    """Is Table 3 over this flight? The AR.Drone on the whole square (its ISE and ISCI are
    integrals over the 40 s)."""
    return (vehicle, trajectory) == (DEFAULT_VEHICLE, DEFAULT_TRAJECTORY) and seconds == _square_seconds()


@lru_cache(maxsize=1)
def _square_seconds() -> float:
    """The square's length [s], loaded once: table_cells asks for every cell."""
    return load_trajectory(DEFAULT_TRAJECTORY).duration
