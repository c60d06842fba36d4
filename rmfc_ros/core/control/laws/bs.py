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
"""Backstepping on the nominal model (Bouabdallah & Siegwart, ICRA 2005), no estimator
(docs/paper/READING.md "Baselines")."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import TABLE2_K_ES, CascadeController, ControllerSpec, gain_vector


@dataclass
class BSGains:
    """a1, a2 per channel [1/s]. Closed loop per channel: s^2 + (a1 + a2) s + (a1 a2 + 1);
    the default a1 = a2 = sqrt(K_ES - 1) of Table 2 gives R-MFC's natural frequency."""

    a1: tuple = tuple(math.sqrt(k - 1.0) for k in TABLE2_K_ES)
    a2: tuple = tuple(math.sqrt(k - 1.0) for k in TABLE2_K_ES)

    def __post_init__(self):
        self.a1 = gain_vector("a1", self.a1)
        self.a2 = gain_vector("a2", self.a2)


class Backstepping(CascadeController):
    """Per channel: z1 = q_d - q, z2 = q' - q_d' - a1 z1,
    a = z1 + q_d'' - a1 (z2 + a1 z1) - a2 z2; position U = m (a + g e3), attitude
    tau = I a + 𝒞 eta'. Its closed loop is z1' = -a1 z1 - z2, z2' = z1 - a2 z2."""

    name = "bs"

    def __init__(self, model, gains: BSGains = None, **kw):
        super().__init__(model, gains or BSGains(), **kw)
        self._mass = model.mass_diag
        self._g = np.array([0.0, 0.0, model.g])

    def _accel(self, sl, e, e_dot, acc_r):
        a1, a2 = self.gains.a1[..., sl], self.gains.a2[..., sl]
        z1 = e
        z2 = -e_dot - a1 * z1
        return z1 + acc_r - a1 * (z2 + a1 * z1) - a2 * z2

    def position_law(self, e, e_dot, acc_r, est):
        return self._mass[..., :3] * (self._accel(slice(0, 3), e, e_dot, acc_r) + self._g)

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        a = self._accel(slice(3, 6), e, e_dot, acc_r)
        return self._mass[..., 3:] * a + self.model.coriolis(eta_dot)


SPEC = ControllerSpec("bs", "BS", Backstepping, BSGains, tuned=("a1", "a2"),
                      reference="Bouabdallah & Siegwart, ICRA 2005")
