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
"""Integral backstepping (Bouabdallah & Siegwart, IROS 2007, "Full control of a
quadrotor"): backstepping with an integral of the tracking error, which removes the
sag a constant unknown force leaves in plain backstepping (laws/bs.py)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import TABLE2_K_ES, CascadeController, ControllerSpec, gain_vector


@dataclass
class IBSGains:
    """c1, c2 [1/s] and lam [1/s^2] per channel (x, y, z, phi, theta, psi); chi_max: the
    integral's bound per channel [m s, rad s] (anti-windup, a choice)."""

    c1: tuple = tuple(math.sqrt(k - 1.0) for k in TABLE2_K_ES)
    c2: tuple = tuple(math.sqrt(k - 1.0) for k in TABLE2_K_ES)
    lam: tuple = (4.0, 4.0, 4.0, 2.0, 2.0, 2.0)
    chi_max: tuple = (2.0, 2.0, 2.0, 0.5, 0.5, 0.5)

    def __post_init__(self):
        for k in ("c1", "c2", "lam", "chi_max"):
            setattr(self, k, gain_vector(k, getattr(self, k)))


class IntegralBackstepping(CascadeController):
    """Per channel, e1 = q_d - q, chi = int e1 dt, e2 = c1 e1 + lam chi + q_d' - q':
        a = q_d'' + (1 + lam - c1^2) e1 + (c1 + c2) e2 - c1 lam chi
    so that V = (e1^2 + e2^2 + lam chi^2) / 2 has V' = -c1 e1^2 - c2 e2^2. Position
    U = m (a + g e3), attitude tau = I a + C(eta') eta'. chi integrates e1 by the
    rectangle rule at the control period, clipped to +-chi_max."""

    name = "ibs"

    def __init__(self, model, gains: IBSGains = None, **kw):
        super().__init__(model, gains or IBSGains(), **kw)
        self._mass = model.mass_diag
        self._g = np.array([0.0, 0.0, model.g])
        self.chi = np.zeros(self._mass.shape)

    def _accel(self, sl, e, e_dot, acc_r):
        G = self.gains
        c1, c2, lam = G.c1[..., sl], G.c2[..., sl], G.lam[..., sl]
        chi = np.clip(self.chi[..., sl] + self.Ts * e, -G.chi_max[..., sl], G.chi_max[..., sl])
        self.chi[..., sl] = chi
        e2 = c1 * e + lam * chi + e_dot
        return acc_r + (1.0 + lam - c1 * c1) * e + (c1 + c2) * e2 - c1 * lam * chi

    def position_law(self, e, e_dot, acc_r, est):
        return self._mass[..., :3] * (self._accel(slice(0, 3), e, e_dot, acc_r) + self._g)

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        return self._mass[..., 3:] * self._accel(slice(3, 6), e, e_dot, acc_r) + self.model.coriolis(eta_dot)


SPEC = ControllerSpec("ibs", "IBS", IntegralBackstepping, IBSGains, tuned=("c1", "c2", "lam"),
                      reference="Bouabdallah & Siegwart, IROS 2007")
