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
"""Incremental nonlinear dynamic inversion (INDI: Smeur, Chu & de Croon, JGCD 2016;
Tal & Karaman, TCST 2021): the outer loop on the (filtered) measured linear
acceleration, the inner loop on the (filtered) measured angular acceleration, each
adding to the input already applied what the acceleration error asks for, so unknown
forces and torques are compensated from measurements, not from a model."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.control.base import (
    TABLE2_K_DI,
    TABLE2_K_ES,
    CascadeController,
    CommandFilter,
    ControllerSpec,
    gain_vector,
)
from rmfc_ros.core.rotations import thrust_direction
from rmfc_ros.core.validation import ConfigError, require_positive


@dataclass
class INDIGains:
    """k_p [1/s^2], k_d [1/s] per axis; filter_wn [rad/s], filter_zeta: the second-order
    low-pass that both the measured accelerations and the applied inputs pass (Smeur et
    al. synchronise them so; they use 50 rad/s on a 1 kHz IMU, here 30 rad/s on 100 Hz
    odometry, where the velocity's derivative is the acceleration measurement)."""

    k_p: tuple = TABLE2_K_ES
    k_d: tuple = TABLE2_K_DI
    filter_wn: tuple = (30.0,)
    filter_zeta: tuple = (0.55,)

    def __post_init__(self):
        self.k_p = gain_vector("k_p", self.k_p)
        self.k_d = gain_vector("k_d", self.k_d)
        self.filter_wn = gain_vector("filter_wn", self.filter_wn, n=1)
        self.filter_zeta = gain_vector("filter_zeta", self.filter_zeta, n=1)


class INDI(CascadeController):
    """Outer: U = U_f + m (x_r'' + k_p e + k_d e' - a_f), a_f the filtered derivative of the
    measured world velocity, U_f the filtered applied thrust vector u1 R(eta) e3.
    Inner (on the cascade's eta_r, eta_r', eta_r''): tau = tau_f + I (eta_r'' + k_p e +
    k_d e' - eta''_f), eta''_f the filtered derivative of the measured Euler rates,
    tau_f the filtered applied torques. The applied input is the law's own commands
    through the vehicle's actuator model, as Smeur et al. estimate it (no actuator feedback
    on this wire): rotor speeds saturated at the vehicle file's limits, and behind their
    first-order lag when its motor_time_constant is not 0 (exact for a held command,
    NominalModel.lag_gain); at 0, the last command's achievable wrench. No estimator node."""

    name = "indi"

    def __init__(self, model, gains: INDIGains = None, **kw):
        super().__init__(model, gains or INDIGains(), **kw)
        wn, zeta = (np.unique(np.ravel(getattr(self.gains, k))) for k in ("filter_wn", "filter_zeta"))
        if len(wn) != 1 or len(zeta) != 1:
            raise ConfigError("the vehicles of a batch share INDI's filter_wn and filter_zeta")
        wn, zeta = require_positive("filter_wn", wn[0]), require_positive("filter_zeta", zeta[0])
        n = 12 if self.batch is None else 12 * self.batch
        self._filter = CommandFilter(self.Ts, wn, zeta, n=n)   # v, eta', U applied, tau applied
        self._u = None
        self._rotors = None      # the rotor speeds [rad/s] the actuator model says the rotors reach
        act = model.actuators
        # the lag's step per period (..., 1), or None: no lag, the rotors follow at once
        self._lag = (model.lag_gain(self.Ts)[..., None] if act is not None and np.any(np.asarray(act[3]) > 0.0)
                     else None)
        self._m = model.mass_diag

    def compute(self, q, q_dot, ref, estimate=None) -> np.ndarray:
        q, q_dot = np.asarray(q, float), np.asarray(q_dot, float)
        if self._u is None:
            self._u = np.concatenate((self.model.gravity[..., 2:3] * np.ones(q.shape[:-1] + (1,)),
                                      np.zeros(q.shape[:-1] + (3,))), -1)
        U_applied = self._u[..., :1] * thrust_direction(q[..., 3:])
        signal = np.concatenate((q_dot, U_applied, self._u[..., 1:]), -1)
        y, y_dot, _ = (a.reshape(signal.shape) for a in self._filter.update(signal.reshape(-1)))
        self._acc_f, self._U_f = y_dot[..., :6], y[..., 6:9]
        self._tau_f = y[..., 9:12]
        cmd = super().compute(q, q_dot, ref, estimate)
        self._u = self._applied(cmd)
        return cmd

    def _applied(self, cmd) -> np.ndarray:
        """The wrench the rotors give over the coming period for cmd: within the vehicle
        file's limits (an increment on a command the rotors cannot follow winds up,
        measured: the f450 fell in a 1 m step), and behind the motors' lag (without it
        INDI's increments chase a wrench the rotors have not reached: every gains file
        lost a Crazyflie with its 72 ms lag)."""
        if self._lag is None:
            return self.model.achievable(cmd)
        target = self.model.rotor_speeds(cmd)
        if self._rotors is None:
            self._rotors = self.model.rotor_speeds(self._u)     # they start at the hover they were trimmed at
        self._rotors = self._rotors + self._lag * (target - self._rotors)
        return self.model.wrench(self._rotors)

    def position_law(self, e, e_dot, acc_r, est):
        G = self.gains
        return self._U_f + self._m[..., :3] * (acc_r + G.k_p[..., :3] * e + G.k_d[..., :3] * e_dot
                                               - self._acc_f[..., :3])

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        G = self.gains
        return self._tau_f + self._m[..., 3:] * (acc_r + G.k_p[..., 3:] * e + G.k_d[..., 3:] * e_dot
                                                 - self._acc_f[..., 3:])


SPEC = ControllerSpec("indi", "INDI", INDI, INDIGains, tuned=("k_p", "k_d"),
                      reference="Smeur, Chu & de Croon, JGCD 2016")
