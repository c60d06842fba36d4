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
"""Revisited model-free control (R-MFC), the paper's law: eq. (9), (27), (31)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import TABLE2_K_DI, TABLE2_K_ES, CascadeController, ControllerSpec, gain_vector
from rmfc_ros.core.validation import require_nonnegative


@dataclass
class RMFCGains:
    """K_ES, K_DI [1/s^2, 1/s] per axis (eq. 27) and the scale matrix kappa (eq. 31)."""

    K_ES: tuple = TABLE2_K_ES
    K_DI: tuple = TABLE2_K_DI
    kappa: tuple = (0.0,) * 6

    def __post_init__(self):
        self.K_ES = gain_vector("K_ES", self.K_ES)
        self.K_DI = gain_vector("K_DI", self.K_DI)
        self.kappa = gain_vector("kappa", self.kappa, require_nonnegative)


class RMFC(CascadeController):
    """IDA-PBC auxiliary input plus compensation of dF^.

    Position: v = K_ES e + K_DI e' [+ chi_r''], u_a = v + g e3 (= v - F),
              U = (1/m + kappa)^-1 (u_a - dF^_chi).
    Attitude: v likewise, u_a = v + I^-1 𝒞 eta', tau = (I^-1 + kappa)^-1 (u_a - dF^_eta).
    """

    name = "rmfc"

    def __init__(self, model, gains: RMFCGains = None, **kw):
        super().__init__(model, gains or RMFCGains(), **kw)
        self._b = model.input_gain + self.gains.kappa
        self._g = np.array([0.0, 0.0, model.g])

    def position_law(self, e, e_dot, acc_r, est):
        G = self.gains
        v = G.K_ES[..., :3] * e + G.K_DI[..., :3] * e_dot + acc_r
        return (v + self._g - est) / self._b[..., :3]

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        G = self.gains
        v = G.K_ES[..., 3:] * e + G.K_DI[..., 3:] * e_dot + acc_r
        u_a = v + self.model.coriolis(eta_dot) / self.model.inertia     # v - F_eta
        return (u_a - est) / self._b[..., 3:]


SPEC = ControllerSpec("rmfc", "R-MFC", RMFC, RMFCGains, estimator_modes=("aligned", "literal"),
                      tuned=("K_ES", "K_DI"), reference="Bouzid, Siguerdidjane & Bestaoui, CCTA 2017")
