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
"""A figure-eight (Lissajous 1:2) through the origin at `height`."""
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
class Figure8Trajectory(Trajectory):
    """x = a sin(theta), y = (b / 2) sin(2 theta): a figure-eight `a` x `b` [m] wide
    crossing at the origin, one figure per `period` [s] (rate ramped over `ramp` [s]),
    at `height` [m] reached over `climb` [s]; yaw = yaw_factor x theta."""

    KIND = "figure8"
    a: float = 2.0
    b: float = 1.0
    period: float = 12.0
    height: float = 1.0
    climb: float = 4.0
    ramp: float = 4.0
    yaw_factor: float = 0.0
    duration: float = 30.0

    def __post_init__(self):
        for k in ("a", "b", "period", "climb", "duration"):
            require_positive(f"figure8.{k}", getattr(self, k))
        require_nonnegative("figure8.ramp", self.ramp)
        require_finite("figure8.height", self.height)
        require_finite("figure8.yaw_factor", self.yaw_factor)

    def sample(self, t: float) -> Reference:
        phase = ramped_phase(t, laps_period(self.period), self.ramp)
        th, a, hb = phase[0], self.a, 0.5 * self.b
        s1, c1, s2, c2 = math.sin(th), math.cos(th), math.sin(2 * th), math.cos(2 * th)
        return curve_reference(t, phase, np.array([a * s1, hb * s2, 0.0]), np.array([a * c1, 2 * hb * c2, 0.0]),
                               np.array([-a * s1, -4 * hb * s2, 0.0]), smooth_step(t, 0.0, self.climb, self.height),
                               self.yaw_factor)
