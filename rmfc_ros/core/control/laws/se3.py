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
"""Geometric tracking control on SE(3) (Lee, Leok & McClamroch, CDC 2010), the default
controller of RotorPy and RotorS: the attitude error is taken on SO(3) and the thrust
along the body z axis, so no Euler angle (and no yaw wrap) enters the law."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import (
    TABLE2_K_DI,
    TABLE2_K_ES,
    CommandFilter,
    Controller,
    ControllerSpec,
    checked_inputs,
    gain_vector,
    state_on_se3,
)
from rmfc_ros.core.rotations import euler_of_rotation
from rmfc_ros.core.validation import ConfigError


@dataclass
class SE3Gains:
    """k_x [1/s^2], k_v [1/s] per position axis and k_R [1/s^2], k_W [1/s] per body axis,
    all at acceleration level (Lee et al.'s gains divided by m and by J), so one file fits
    any vehicle. Defaults: Table 2's K_ES, K_DI."""

    k_x: tuple = TABLE2_K_ES[:3]
    k_v: tuple = TABLE2_K_DI[:3]
    k_R: tuple = TABLE2_K_ES[3:]
    k_W: tuple = TABLE2_K_DI[3:]
    # 1: Lee et al.'s desired angular velocity and its rate (Wd, Wd' from differencing Rd);
    # 0: RotorPy's SE3Control (3.0.0), which takes Wd = (0, 0, yaw rate) in the body frame
    # and no Wd' term. Not tuned: a choice of law, kept with the gains it was flown with.
    angular_velocity_feedforward: float = 1.0

    def __post_init__(self):
        for k in ("k_x", "k_v", "k_R", "k_W"):
            setattr(self, k, gain_vector(k, getattr(self, k), n=3))
        a = np.asarray(self.angular_velocity_feedforward, float)
        if not (np.all(a == 0.0) or np.all(a == 1.0) or (a.ndim == 1 and np.isin(a, (0.0, 1.0)).all())):
            raise ConfigError(f"angular_velocity_feedforward is 1 (Lee et al.) or 0 (RotorPy's SE3Control), "
                              f"got {self.angular_velocity_feedforward!r}")
        self.angular_velocity_feedforward = a


def _vee(S):
    """(..., 3) of skew matrices (..., 3, 3)."""
    return np.stack((S[..., 2, 1], S[..., 0, 2], S[..., 1, 0]), -1)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


class SE3(Controller):
    """Lee et al. (their eq. 15-16, z up):
        F = m (-k_x e_x - k_v e_v + g e3 + x_d''),   f = F . R e3,
        b3d = F / |F|, b2d = b3d x b1c / |.|, b1d = b2d x b3d, b1c = (cos psi_d, sin psi_d, 0),
        e_R = vee(Rd^T R - R^T Rd) / 2,   e_W = W - R^T Rd Wd,
        M = J (-k_R e_R - k_W e_W) + W x J W - J (hat(W) R^T Rd Wd - R^T Rd Wd').
    With angular_velocity_feedforward 0 it is RotorPy's SE3Control: e_W = W - (0, 0, psi_d'),
    and no Wd' term.
    Wd and Wd' come from differencing Rd at the control period (Wd^ = Rd^T (Rd - Rd_prev)
    / Ts, skew part), smoothed by the command filter (command_filter_wn), the job the
    filter does for the cascade's eta_r', eta_r''."""

    name = "se3"

    def __init__(self, model, gains: SE3Gains = None, **kw):
        super().__init__(model, gains or SE3Gains(), **kw)
        n = 3 if self.batch is None else 3 * self.batch
        self.filter = CommandFilter(self.Ts, kw.get("command_filter_wn", 0.0), n=n)
        self._Rd = None

    def compute(self, q, q_dot, ref, estimate=None) -> np.ndarray:
        q, q_dot, _ = checked_inputs(q, q_dot, estimate)
        G, md = self.gains, self.model.mass_diag
        x, v, R, W = state_on_se3(q, q_dot)
        ff = 1.0 if self.feedforward else 0.0
        F = md[..., :3] * (-G.k_x * (x - ref.position) - G.k_v * (v - ref.velocity)
                           + np.array([0.0, 0.0, self.model.g]) + ff * ref.acceleration)
        # the thrust direction leans at most max_tilt from the vertical
        horiz = np.linalg.norm(F[..., :2], axis=-1, keepdims=True)
        cap = np.maximum(F[..., 2:], 1e-9) * np.tan(self.max_tilt)
        F = np.concatenate((F[..., :2] * np.minimum(1.0, cap / np.maximum(horiz, 1e-12)),
                            np.maximum(F[..., 2:], 1e-9 * md[..., :1])), -1)
        b3 = _unit(F)
        b1c = np.broadcast_to([np.cos(ref.yaw), np.sin(ref.yaw), 0.0], b3.shape)
        b2 = _unit(np.cross(b3, b1c))
        Rd = np.stack((np.cross(b2, b3), b2, b3), -1)
        Rprev = Rd if self._Rd is None else self._Rd
        self._Rd = Rd
        Wd_raw = _vee(0.5 * (np.swapaxes(Rd, -1, -2) @ (Rd - Rprev) - np.swapaxes(Rd - Rprev, -1, -2) @ Rd)) / self.Ts
        Wd, Wd_dot, _ = (a.reshape(Wd_raw.shape) for a in self.filter.update(Wd_raw.reshape(-1)))
        RtRd = np.swapaxes(R, -1, -2) @ Rd
        eR = 0.5 * _vee(np.swapaxes(Rd, -1, -2) @ R - RtRd)
        a = G.angular_velocity_feedforward[..., None]
        yaw_rate = np.zeros_like(W)
        yaw_rate[..., 2] = ref.yaw_rate
        Wd_b = a * (RtRd @ Wd[..., None])[..., 0] + (1.0 - a) * yaw_rate
        eW = W - Wd_b
        J = md[..., 3:]
        JW = J * W
        M = (J * (-G.k_R * eR - G.k_W * eW) + np.cross(W, JW)
             - a * J * (np.cross(W, Wd_b) - (RtRd @ Wd_dot[..., None])[..., 0]))
        f = np.sum(F * R[..., :, 2], -1)
        eta_d = euler_of_rotation(Rd)        # logged (eq. 35); yaw as the reference gives it,
        eta_d[..., 2] = ref.yaw                # unwrapped like the measured one
        self.eta_ref = eta_d
        return np.concatenate((np.maximum(f, 0.0)[..., None], M), -1)


SPEC = ControllerSpec("se3", "SE(3)", SE3, SE3Gains, tuned=("k_x", "k_v", "k_R", "k_W"),
                      reference="Lee, Leok & McClamroch, CDC 2010")
