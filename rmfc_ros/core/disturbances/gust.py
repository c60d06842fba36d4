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
"""Eq. (38) of the paper: a wind gust as an acceleration, scenario key `wind`."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import ConfigError, require_finite, require_vector


@dataclass
class WindGust:
    """The same acceleration a(t) [m/s^2] on x, y, z for t_start < t <= t_end,

        a(t) = sum_i A_i sin(pi (t - t_ref) / P_i),  A = (0.8, 0.4, 0.08, 0.056),
                                                     P = (31, 7, 2, 11) s, t_ref = 30 s,
    times a per-axis sign. Only z sign -1 (the gust lifts) reproduces Table 3's ISCI drop.
    """

    KEY = "wind"
    KIND = "acceleration"
    t_start: float = 10.0
    t_end: float = 30.0
    t_ref: float = 30.0
    amplitudes: tuple = (0.8, 0.4, 0.08, 0.056)
    periods: tuple = (31.0, 7.0, 2.0, 11.0)
    axis_sign: tuple = (1.0, 1.0, -1.0)

    def __post_init__(self):
        self.t_start = require_finite("wind.t_start", self.t_start)
        self.t_end = require_finite("wind.t_end", self.t_end)
        self.t_ref = require_finite("wind.t_ref", self.t_ref)
        n = len(self.amplitudes) if hasattr(self.amplitudes, "__len__") else 1
        self.terms = list(zip(require_vector("wind.amplitudes", self.amplitudes, n),
                              require_vector("wind.periods", self.periods, n)))
        if any(P == 0 for _, P in self.terms):
            raise ConfigError("wind.periods must not be 0")
        self.sign = require_vector("wind.axis_sign", self.axis_sign, 3)

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "WindGust":
        return cls(**params_from_dict(cls, d, "wind"))

    def magnitude(self, t: float) -> float:
        if not (self.t_start < t <= self.t_end):
            return 0.0
        return sum(A * math.sin(math.pi * (t - self.t_ref) / P) for A, P in self.terms)

    def accel(self, t: float):
        a = self.magnitude(t)
        return a * self.sign[0], a * self.sign[1], a * self.sign[2]


class GustBatch:
    """N gusts at once (one per vehicle, each its own terms): accel(t) -> (N, 3)."""

    def __init__(self, items: list[WindGust]):
        if len({len(g.terms) for g in items}) != 1:
            raise ConfigError("a batch of wind gusts must have the same number of terms")
        self.A = np.array([[a for a, _ in g.terms] for g in items])
        self.P = np.array([[p for _, p in g.terms] for g in items])
        self.t0, self.t1, self.tref = (np.array([getattr(g, k) for g in items]) for k in ("t_start", "t_end", "t_ref"))
        self.sign = np.array([g.sign for g in items])

    def accel(self, t: float) -> np.ndarray:
        on = (self.t0 < t) & (t <= self.t1)
        a = np.sum(self.A * np.sin(np.pi * (t - self.tref)[:, None] / self.P), axis=1) * on
        return a[:, None] * self.sign


WindGust.batch = staticmethod(GustBatch)
