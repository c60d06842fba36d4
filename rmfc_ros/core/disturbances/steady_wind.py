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
"""A steady wind as air velocity (scenario key `air_wind`): the vehicle's friction acts on
its velocity relative to the air (rmfc_ros.plant.paper), so the force grows with the drag
coefficients of the vehicle file, not a prescribed acceleration as eq. (38)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import require_finite, require_vector


@dataclass
class SteadyWind:
    """Air velocity `velocity` [m/s] (world, ENU) for t_start < t <= t_end [s], still air
    outside; a ramp of `ramp` [s] at each end keeps the force continuous."""

    KEY = "air_wind"
    KIND = "air"
    EXAMPLE = {"velocity": [4.0, 0.0, 0.0]}   # the contract flights' parameters (test_registries)
    velocity: tuple = (3.0, 0.0, 0.0)
    t_start: float = 0.0
    t_end: float = 1e9
    ramp: float = 1.0

    def __post_init__(self):
        self.v = require_vector("air_wind.velocity", self.velocity, 3)
        self.t_start = require_finite("air_wind.t_start", self.t_start)
        self.t_end = require_finite("air_wind.t_end", self.t_end)
        self.ramp = max(require_finite("air_wind.ramp", self.ramp), 1e-9)

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "SteadyWind":
        return cls(**params_from_dict(cls, d, "air_wind"))

    def air(self, t: float):
        if not (self.t_start < t <= self.t_end):
            return 0.0, 0.0, 0.0
        f = min(1.0, (t - self.t_start) / self.ramp, (self.t_end - t) / self.ramp)
        return self.v[0] * f, self.v[1] * f, self.v[2] * f


class SteadyWindBatch:
    """N steady winds: air(t) -> (N, 3)."""

    def __init__(self, items: list[SteadyWind]):
        self.v = np.array([w.v for w in items])
        self.t0, self.t1, self.ramp = (np.array([getattr(w, k) for w in items]) for k in ("t_start", "t_end", "ramp"))

    def air(self, t: float) -> np.ndarray:
        on = (self.t0 < t) & (t <= self.t1)
        f = np.minimum(np.minimum(1.0, (t - self.t0) / self.ramp), (self.t1 - t) / self.ramp) * on
        return self.v * f[:, None]


SteadyWind.batch = staticmethod(SteadyWindBatch)
