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
"""The controller template, the Euler cascade the paper's three laws share, and the
pieces a law is built of (gain vectors, the command filter).

Template (Controller): a law is constructed as cls(model, gains, Ts=, feedforward=,
command_filter_wn=, max_tilt=, estimator_mode=) and answers

    compute(q, q_dot, ref, estimate) -> np.array([u1 [N], u2, u3, u4 [N m]])

q, q_dot: measured generalized coordinates (x, y, z, phi, theta, psi) and their rates
(world velocity, ZYX Euler rates), shape (6,) each -- R and the body rates follow from
them (state_on_se3), so a law on SE(3) needs nothing else; ref: trajectories.Reference;
estimate: the estimator's output, shape (6,) (dF^ for R-MFC, F^ for MFC, zeros without
an estimator). eta_ref: the attitude reference of the last step, (3,) [rad], for logs.

Cascade (docs/paper/READING.md "Virtual inputs", "The R-MFC law"): a position law gives the thrust
vector U [N] in the world; eq. (4)-(5) turn it into u1 [N] and the reference roll and
pitch; a command filter gives their rates and accelerations; an attitude law gives the
torques (u2, u3, u4) [N m]. The paper's gains act at acceleration level per axis
(docs/paper/READING.md "Gains"): e'' + K_DI e' + K_ES e = 0 with e = q_r - q.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.linalg import expm

from rmfc_ros.core.model import NominalModel, thrust_vector_to_attitude
from rmfc_ros.core.rotations import euler_rates_to_body_rates, rotation
from rmfc_ros.core.trajectories.base import Reference
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive, require_vector

# Table 2 of the paper, order (x, y, z, phi, theta, psi).
TABLE2_K_ES = (23.33, 22.19, 21.77, 18.77, 20.672, 19.16)
TABLE2_K_DI = (5.05, 4.86, 4.99, 4.51, 5.00, 4.58)


@dataclass(frozen=True)
class ControllerSpec:
    """A registry entry (rmfc_ros.core.control.laws: one module per law defines SPEC).

    name: registry key, CLI and parameter choice, gains file config/gains/<name>.yaml;
    label: its name in tables; cls: the law (Controller); gains: its gains dataclass;
    estimator_modes: the estimator modes it runs with, the default first, () for none;
    tuned: the gains fields the genetic algorithm tunes (experiments/tuning.py);
    reference: where the law comes from."""

    name: str
    label: str
    cls: type
    gains: type
    estimator_modes: tuple = ()
    tuned: tuple = ()
    reference: str = ""


def gain_vector(name, value, check=require_positive, n: int = 6) -> np.ndarray:
    """n gains (default one per generalized coordinate), each passing `check`; a batch's
    (N, n) array (rmfc_ros.experiments.batch) is taken as it is."""
    a = np.asarray(value, dtype=object if isinstance(value, str) else None)
    if a.ndim == 2 and a.dtype != object:
        return a.astype(float)
    return np.array(require_vector(name, value, n, check))


def gains_from_dict(cls, d: dict | None):
    """Gains of type cls from a mapping (a gains YAML); unknown keys are refused."""
    d = dict(d or {})
    names = {f.name for f in fields(cls)}
    unknown = set(d) - names
    if unknown:
        raise ConfigError(f"unknown {cls.__name__} keys {sorted(unknown)}; expected {sorted(names)}")
    return cls(**d)


def gains_to_dict(gains) -> dict:
    """A gains object as plain lists (a scalar field, a float), the mapping a gains YAML
    holds (None entries left out)."""
    def plain(v):
        return round(float(v), 9) if np.ndim(v) == 0 else [round(float(x), 9) for x in v]
    return {f.name: plain(getattr(gains, f.name)) for f in fields(gains) if getattr(gains, f.name) is not None}


class CommandFilter:
    """Second-order command filter y'' = wn^2 (r - y) - 2 zeta wn y' per channel, giving
    the reference angles' rates and accelerations the attitude loop needs (docs/paper/READING.md
    "Cascade"). Exact discretisation at Ts with a first-order hold: r is taken to ramp
    linearly between samples, so a ramp passes with no staircase ripple on y''.
    wn = 0 selects plain backward finite differences (exact on noise-free samples).

    update(r) with r shape (n,) -> (y, y', y''), each (n,), [rad, rad/s, rad/s^2].
    """

    def __init__(self, Ts: float, wn: float, zeta: float = 1.0, n: int = 2):
        self.Ts = require_positive("Ts", Ts)
        self.wn = require_nonnegative("command_filter_wn", wn)
        self.zeta = require_positive("command_filter_zeta", zeta)
        self.n = n
        if self.wn > 0:
            # augmented state (y, y', r, r'), r' constant over the interval (FOH)
            M = np.zeros((4, 4))
            M[0, 1] = 1.0
            M[1, :3] = (-wn * wn, -2 * zeta * wn, wn * wn)
            M[2, 3] = 1.0
            E = expm(M * Ts)
            self._Phi = E[:2, :2]
            self._G0 = E[:2, 2:3]          # weight of r_{k-1}, as a column (2, 1)
            self._G1 = E[:2, 3:4] / Ts     # weight of (r_k - r_{k-1})
        self._S = None                     # (y; y'), shape (2, n)

    def update(self, r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r = np.array(r, dtype=float)
        if self._S is None:
            self._S, self._r = np.stack((r, np.zeros(self.n))), r
            return r.copy(), np.zeros(self.n), np.zeros(self.n)
        if self.wn > 0:
            # all channels in one step: (y; y')_k = Phi (y; y')_{k-1} + G0 r_{k-1} + G1 dr
            S = self._Phi @ self._S + self._G0 * self._r + self._G1 * (r - self._r)
            ydd = self.wn ** 2 * (r - S[0]) - 2 * self.zeta * self.wn * S[1]
        else:
            yd = (r - self._S[0]) / self.Ts
            S = np.stack((r, yd))
            ydd = (yd - self._S[1]) / self.Ts
        self._S, self._r = S, r
        return S[0].copy(), S[1].copy(), ydd


def wrap_angle(a):
    """Angle(s) wrapped to [-pi, pi)."""
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def state_on_se3(q, q_dot) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(position (..., 3) [m], world velocity (..., 3) [m/s], R (..., 3, 3) body -> world,
    body rates (..., 3) [rad/s]) of generalized coordinates: what a law on SE(3) works with."""
    q, q_dot = np.asarray(q, float), np.asarray(q_dot, float)
    return (q[..., :3], q_dot[..., :3], rotation(q[..., 3:]),
            euler_rates_to_body_rates(q[..., 3:], q_dot[..., 3:]))


class Controller:
    """Template of a control law (module docstring). Subclasses set `name` (the registry
    key) and implement compute()."""

    name = ""
    estimator_mode: str | None = None

    def __init__(self, model: NominalModel, gains=None, *, Ts: float = 0.01, feedforward: bool = True,
                 command_filter_wn: float = 0.0, max_tilt: float = math.radians(60),
                 estimator_mode: str | None = None, batch: int | None = None):
        self.model = model
        self.batch = batch            # None: one vehicle, (6,) arrays; N: (N, 6) arrays
        self.gains = gains
        self.Ts = require_positive("Ts", Ts)
        self.feedforward = bool(feedforward)
        self.max_tilt = require_positive("max_tilt", max_tilt)
        if self.max_tilt >= math.pi / 2:
            raise ConfigError(f"max_tilt must be below pi/2 rad, got {max_tilt}")
        self.estimator_mode = estimator_mode
        self.eta_ref = np.zeros(3 if batch is None else (batch, 3))

    def compute(self, q, q_dot, ref: Reference, estimate=None) -> np.ndarray:
        raise NotImplementedError


def checked_inputs(q, q_dot, estimate):
    """(q, q_dot, estimate) as float arrays, estimate zeros if None; ValueError for a
    non-finite one (the node then sends no command)."""
    q = np.asarray(q, float)
    q_dot = np.asarray(q_dot, float)
    est = np.zeros(q.shape) if estimate is None else np.asarray(estimate, float)
    if not (np.isfinite(q).all() and np.isfinite(q_dot).all() and np.isfinite(est).all()):
        raise ValueError("non-finite measurement or estimate")
    return q, q_dot, est


class CascadeController(Controller):
    """Position law -> eq. (4)-(5) -> command filter -> attitude law, shared by all three.

    Subclasses give position_law(e, e_dot, acc_r, est) -> U [N], shape (..., 3), and
    attitude_law(e, e_dot, acc_r, eta_dot, est) -> tau [N m], shape (..., 3). e = ref - meas.
    Both are elementwise over a leading vehicle axis (gains (..., 6), model arrays
    (..., 6)), so the same law flies one vehicle or a batch (rmfc_ros.core.batch).
    feedforward: add chi_r'' to the position law (on: the working default; off: eq. 31 as
    printed, the paper-literal variant).
    """

    def __init__(self, model: NominalModel, gains=None, **kw):
        super().__init__(model, gains, **kw)
        n = 2 if self.batch is None else 2 * self.batch
        self.filter = CommandFilter(self.Ts, kw.get("command_filter_wn", 0.0), n=n)

    def compute(self, q, q_dot, ref: Reference, estimate=None) -> np.ndarray:
        """(4,) for q, q_dot, estimate (6,); (N, 4) for (N, 6) (a batch of N)."""
        q, q_dot, est = checked_inputs(q, q_dot, estimate)
        ff = 1.0 if self.feedforward else 0.0
        U = self.position_law(ref.position - q[..., :3], ref.velocity - q_dot[..., :3],
                              ff * ref.acceleration, est[..., :3])
        u1, phi_r, theta_r = thrust_vector_to_attitude(U, ref.yaw, self.max_tilt)
        if self.batch is None:     # one vehicle: no reshaping (the nodes' every step)
            ang, ang_d, ang_dd = self.filter.update((phi_r, theta_r))
            self.eta_ref = eta_r = np.array([ang[0], ang[1], ref.yaw])
            tau = self.attitude_law(wrap_angle(eta_r - q[3:]), np.array([ang_d[0], ang_d[1], ref.yaw_rate]) - q_dot[3:],
                                    np.array([ang_dd[0], ang_dd[1], ref.yaw_acceleration]), q_dot[3:], est[3:])
            return np.array([u1, tau[0], tau[1], tau[2]])
        # the filter's channels: (phi_1, theta_1, phi_2, theta_2, ...)
        ang, ang_d, ang_dd = (a.reshape(u1.shape + (2,)) for a in
                              self.filter.update(np.stack((phi_r, theta_r), -1).reshape(-1)))
        yaw = np.broadcast_to([ref.yaw, ref.yaw_rate, ref.yaw_acceleration], u1.shape + (3,))
        eta_r = np.concatenate((ang, yaw[..., :1]), -1)
        self.eta_ref = eta_r          # the attitude reference of this step (eq. 35's eta_r)
        eta_r_dot = np.concatenate((ang_d, yaw[..., 1:2]), -1)
        eta_r_ddot = np.concatenate((ang_dd, yaw[..., 2:]), -1)
        # The attitude loop always gets eta_r' and eta_r'': without them the cascade with
        # Table 2 gains diverges (docs/paper/READING.md "Cascade"); the switch is eq. 31's chi_r''.
        tau = self.attitude_law(wrap_angle(eta_r - q[..., 3:]), eta_r_dot - q_dot[..., 3:],
                                eta_r_ddot, q_dot[..., 3:], est[..., 3:])
        return np.concatenate((u1[..., None], tau), -1)

    def position_law(self, e, e_dot, acc_r, est):
        raise NotImplementedError

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        raise NotImplementedError
