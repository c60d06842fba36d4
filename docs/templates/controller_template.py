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
"""A controller template: copy to rmfc_ros/core/control/laws/<name>.py, rename, fill in,
and give it config/gains/<name>.yaml. The registry finds its SPEC; `rmfc run
--controller <name>`, `rmfc table`, `rmfc tune`, the nodes' `controller` parameter and
`rmfc list` then know it (docs/extending.md). This one is a PD with gravity
compensation on the Euler cascade of eq. 4-5; test_templates.py flies it.

Shapes: e, e_dot, acc_r (3,) per loop, or (N, 3) in a batch (experiments/batch.py):
write the law with [..., :3] indexing and it serves both.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import CascadeController, ControllerSpec, gain_vector


@dataclass
class TemplateGains:
    """Per axis (x, y, z, phi, theta, psi): kp [1/s^2], kd [1/s] at acceleration level."""

    kp: tuple = (6.0, 6.0, 8.0, 150.0, 150.0, 40.0)
    kd: tuple = (4.0, 4.0, 5.0, 22.0, 22.0, 10.0)

    def __post_init__(self):
        self.kp = gain_vector("kp", self.kp)    # a checked (6,) array, or a batch's (N, 6)
        self.kd = gain_vector("kd", self.kd)


class TemplateLaw(CascadeController):
    """position_law -> U [N] (world thrust vector, eq. 4-5 turn it into u1 and the reference
    angles); attitude_law -> tau [N m]. est: the estimator's output (None without one)."""

    name = "template"

    def __init__(self, model, gains: TemplateGains = None, **kw):
        super().__init__(model, gains or TemplateGains(), **kw)
        self._m = model.mass_diag                      # (6,) [kg, kg m^2]
        self._g = np.array([0.0, 0.0, model.g])        # [m/s^2]

    def position_law(self, e, e_dot, acc_r, est):
        g = self.gains
        return self._m[..., :3] * (g.kp[..., :3] * e + g.kd[..., :3] * e_dot + acc_r + self._g)

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        g = self.gains
        return self._m[..., 3:] * (g.kp[..., 3:] * e + g.kd[..., 3:] * e_dot + acc_r)


# estimator_modes=("aligned",) would give it an estimator node; tuned: the GA's genome
SPEC = ControllerSpec("template", "Template", TemplateLaw, TemplateGains, tuned=("kp", "kd"),
                      reference="docs/templates/controller_template.py")
