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
"""A horizontal circle through the origin, flown at `height` after an eq. (36) climb."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.trajectories.base import (
    Reference,
    Trajectory,
    curve_reference,
    laps_period,
    ramped_phase,
    smooth_step,
)
from rmfc_ros.core.validation import require_finite, require_nonnegative, require_positive


@dataclass(frozen=True)
class CircleTrajectory(Trajectory):
    """Radius [m], one lap per `period` [s] counter-clockwise, centre at (-radius, 0) so
    it starts at the origin; the lap rate ramps up over `ramp` [s]; the altitude rises
    to `height` [m] over `climb` [s]. yaw = yaw_factor x phase (1: the nose turns once
    per lap, winding past pi; 0: fixed heading)."""

    KIND = "circle"
    radius: float = 1.5
    period: float = 10.0
    height: float = 1.0
    climb: float = 4.0
    ramp: float = 4.0
    yaw_factor: float = 1.0
    duration: float = 30.0

    def __post_init__(self):
        for k in ("radius", "period", "climb", "duration"):
            require_positive(f"circle.{k}", getattr(self, k))
        require_nonnegative("circle.ramp", self.ramp)
        require_finite("circle.height", self.height)
        require_finite("circle.yaw_factor", self.yaw_factor)

    def sample(self, t: float) -> Reference:
        phase = ramped_phase(t, laps_period(self.period), self.ramp)
        c, s, R = math.cos(phase[0]), math.sin(phase[0]), self.radius
        return curve_reference(t, phase, np.array([R * c - R, R * s, 0.0]), np.array([-R * s, R * c, 0.0]),
                               np.array([-R * c, -R * s, 0.0]), smooth_step(t, 0.0, self.climb, self.height),
                               self.yaw_factor)
