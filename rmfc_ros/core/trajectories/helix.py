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
"""A helix: the circle climbing `pitch` metres per lap."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.trajectories.base import Reference, Trajectory, curve_reference, laps_period, ramped_phase
from rmfc_ros.core.validation import require_finite, require_nonnegative, require_positive


@dataclass(frozen=True)
class HelixTrajectory(Trajectory):
    """Radius [m], one lap per `period` [s] (rate ramped over `ramp` [s]), centre at
    (-radius, 0), z = pitch x theta / 2 pi [m]; yaw = yaw_factor x theta."""

    KIND = "helix"
    radius: float = 1.5
    period: float = 10.0
    pitch: float = 0.5
    ramp: float = 4.0
    yaw_factor: float = 1.0
    duration: float = 30.0

    def __post_init__(self):
        for k in ("radius", "period", "duration"):
            require_positive(f"helix.{k}", getattr(self, k))
        require_nonnegative("helix.ramp", self.ramp)
        require_finite("helix.pitch", self.pitch)
        require_finite("helix.yaw_factor", self.yaw_factor)

    def sample(self, t: float) -> Reference:
        phase = ramped_phase(t, laps_period(self.period), self.ramp)
        c, s, R, k = math.cos(phase[0]), math.sin(phase[0]), self.radius, self.pitch / (2 * math.pi)
        return curve_reference(t, phase, np.array([R * c - R, R * s, k * phase[0]]), np.array([-R * s, R * c, k]),
                               np.array([-R * c, -R * s, 0.0]), (0.0, 0.0, 0.0), self.yaw_factor)
