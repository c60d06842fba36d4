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
"""Classic model-free control, iPD (Fliess & Join; the paper's ref. [5], eq. 11 with
K_I = 0 and docs/paper/READING.md's sign)."""
from __future__ import annotations

from dataclasses import dataclass

from rmfc_ros.core.control.base import TABLE2_K_DI, TABLE2_K_ES, CascadeController, ControllerSpec, gain_vector


@dataclass
class MFCGains:
    """K_P, K_D per axis [1/s^2, 1/s]; alpha_scale: alpha per axis as a multiple of the
    vehicle's Bc = M^-1 (its vehicle file's, NominalModel.design_gain: a scenario's model
    error does not move a model-free design constant), so one gains file fits any vehicle."""

    K_P: tuple = TABLE2_K_ES
    K_D: tuple = TABLE2_K_DI
    alpha_scale: tuple = (1.0,) * 6

    def __post_init__(self):
        self.K_P = gain_vector("K_P", self.K_P)
        self.K_D = gain_vector("K_D", self.K_D)
        self.alpha_scale = gain_vector("alpha_scale", self.alpha_scale)


class MFC(CascadeController):
    """u = (-F^ + q_r'' + K_P e + K_D e') / alpha per axis, alpha = alpha_scale Bc(vehicle)."""

    name = "mfc"

    def __init__(self, model, gains: MFCGains = None, **kw):
        super().__init__(model, gains or MFCGains(), **kw)
        self.alpha = model.design_gain * self.gains.alpha_scale

    def position_law(self, e, e_dot, acc_r, est):
        G = self.gains
        return (-est + acc_r + G.K_P[..., :3] * e + G.K_D[..., :3] * e_dot) / self.alpha[..., :3]

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        G = self.gains
        return (-est + acc_r + G.K_P[..., 3:] * e + G.K_D[..., 3:] * e_dot) / self.alpha[..., 3:]


SPEC = ControllerSpec("mfc", "MFC", MFC, MFCGains, estimator_modes=("mfc", "mfc_literal"),
                      tuned=("K_P", "K_D", "alpha_scale"), reference="Fliess & Join 2013, iPD")
