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
"""A PD controller with feed-forward: the worked example of a new law (docs/extending.md), in one
file (plus config/gains/pd.yaml). It uses the cascade (eq. 4-5, command filter) and
model-based gravity and inertia compensation, no estimator."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import CascadeController, ControllerSpec, gain_vector


@dataclass
class PDGains:
    """kp [1/s^2], kd [1/s] per axis (x, y, z, phi, theta, psi)."""

    kp: tuple = (6.0, 6.0, 8.0, 150.0, 150.0, 40.0)
    kd: tuple = (4.0, 4.0, 5.0, 22.0, 22.0, 10.0)

    def __post_init__(self):
        self.kp = gain_vector("kp", self.kp)
        self.kd = gain_vector("kd", self.kd)


class PD(CascadeController):
    """U = m (kp e + kd e' + chi_r'' + g e3); tau = I (kp e + kd e' + eta_r'')."""

    name = "pd"

    def __init__(self, model, gains: PDGains = None, **kw):
        super().__init__(model, gains or PDGains(), **kw)
        self._m = model.mass_diag
        self._g = np.array([0.0, 0.0, model.g])

    def position_law(self, e, e_dot, acc_r, est):
        return self._m[..., :3] * (self.gains.kp[..., :3] * e + self.gains.kd[..., :3] * e_dot + acc_r + self._g)

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        return self._m[..., 3:] * (self.gains.kp[..., 3:] * e + self.gains.kd[..., 3:] * e_dot + acc_r)


SPEC = ControllerSpec("pd", "PD+FF", PD, PDGains, tuned=("kp", "kd"), reference="docs/extending.md")
