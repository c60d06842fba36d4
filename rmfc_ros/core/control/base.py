"""The three controllers of the paper behind one interface, and the cascade they share.

Cascade (READING.md "Virtual inputs", "The R-MFC law"): a position law gives the thrust
vector U [N] in the world; eq. (4)-(5) turn it into u1 [N] and the reference roll and
pitch; a command filter gives their rates and accelerations; an attitude law gives the
torques (u2, u3, u4) [N m]. All gains act at acceleration level per axis (READING.md
"Gains"): e'' + K_DI e' + K_ES e = 0 with e = q_r - q.

    controller.compute(q, q_dot, ref, estimate) -> np.array([u1, u2, u3, u4])

q, q_dot: measured generalized coordinates (x, y, z, phi, theta, psi) and their rates,
shape (6,); ref: trajectory.Reference; estimate: the estimator's output, shape (6,)
(dF^ for R-MFC, F^ for MFC, unused by BS).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.linalg import expm

from rmfc_ros.core.model import NominalModel, thrust_vector_to_attitude
from rmfc_ros.core.trajectories.square import Reference
from rmfc_ros.core.validation import (ConfigError, require_nonnegative, require_positive,
                                 require_vector)

# Table 2 of the paper, order (x, y, z, phi, theta, psi).
TABLE2_K_ES = (23.33, 22.19, 21.77, 18.77, 20.672, 19.16)
TABLE2_K_DI = (5.05, 4.86, 4.99, 4.51, 5.00, 4.58)


def _gain_vector(name, value, check=require_positive) -> np.ndarray:
    return np.array(require_vector(name, value, 6, check))


@dataclass
class RMFCGains:
    """R-MFC (eq. 27, 31): K_ES, K_DI [1/s^2, 1/s] per axis and the scale matrix kappa."""

    K_ES: tuple = TABLE2_K_ES
    K_DI: tuple = TABLE2_K_DI
    kappa: tuple = (0.0,) * 6

    def __post_init__(self):
        self.K_ES = _gain_vector("K_ES", self.K_ES)
        self.K_DI = _gain_vector("K_DI", self.K_DI)
        self.kappa = _gain_vector("kappa", self.kappa, require_nonnegative)


@dataclass
class MFCGains:
    """Classic MFC / iPD (eq. 11 without integral): K_P, K_D per axis; alpha (None = Bc)."""

    K_P: tuple = TABLE2_K_ES
    K_D: tuple = TABLE2_K_DI
    alpha: tuple | None = None

    def __post_init__(self):
        self.K_P = _gain_vector("K_P", self.K_P)
        self.K_D = _gain_vector("K_D", self.K_D)
        if self.alpha is not None:
            self.alpha = _gain_vector("alpha", self.alpha)


@dataclass
class BSGains:
    """Backstepping (Bouabdallah & Siegwart 2005): a1, a2 per channel [1/s].

    Closed loop per channel: s^2 + (a1 + a2) s + (a1 a2 + 1). The default
    a1 = a2 = sqrt(K_ES - 1) of Table 2 gives R-MFC's natural frequency.
    """

    a1: tuple = tuple(math.sqrt(k - 1.0) for k in TABLE2_K_ES)
    a2: tuple = tuple(math.sqrt(k - 1.0) for k in TABLE2_K_ES)

    def __post_init__(self):
        self.a1 = _gain_vector("a1", self.a1)
        self.a2 = _gain_vector("a2", self.a2)


def gains_from_dict(cls, d: dict | None):
    """Gains of type cls from a mapping (a gains YAML); unknown keys are refused."""
    d = dict(d or {})
    names = {f.name for f in fields(cls)}
    unknown = set(d) - names
    if unknown:
        raise ConfigError(f"unknown {cls.__name__} keys {sorted(unknown)}; expected {sorted(names)}")
    return cls(**d)


def gains_to_dict(gains) -> dict:
    """A gains object as plain lists, the mapping a gains YAML holds (None entries left out)."""
    return {f.name: [round(float(x), 9) for x in getattr(gains, f.name)]
            for f in fields(gains) if getattr(gains, f.name) is not None}


class CommandFilter:
    """Second-order command filter y'' = wn^2 (r - y) - 2 zeta wn y' per channel, giving
    the reference angles' rates and accelerations the attitude loop needs (READING.md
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


class CascadeController:
    """Position law -> eq. (4)-(5) -> command filter -> attitude law, shared by all three.

    Subclasses give position_law(e, e_dot, acc_r, est) -> U [N], shape (3,), and
    attitude_law(e, e_dot, acc_r, eta_dot, est) -> tau [N m], shape (3,). e = ref - meas.
    feedforward: add chi_r'' to the position law (on: the working default; off: eq. 31 as
    printed, the paper-literal variant).
    """

    name = ""
    estimator_mode: str | None = None

    def __init__(self, model: NominalModel, Ts: float = 0.01, feedforward: bool = True,
                 command_filter_wn: float = 0.0, max_tilt: float = math.radians(60)):
        self.model = model
        self.Ts = Ts
        self.feedforward = bool(feedforward)
        self.max_tilt = require_positive("max_tilt", max_tilt)
        if self.max_tilt >= math.pi / 2:
            raise ConfigError(f"max_tilt must be below pi/2 rad, got {max_tilt}")
        self.filter = CommandFilter(Ts, command_filter_wn, n=2)
        self.eta_ref = np.zeros(3)

    def compute(self, q, q_dot, ref: Reference, estimate=None) -> np.ndarray:
        q = np.asarray(q, float)
        q_dot = np.asarray(q_dot, float)
        est = np.zeros(6) if estimate is None else np.asarray(estimate, float)
        if not (np.isfinite(q).all() and np.isfinite(q_dot).all() and np.isfinite(est).all()):
            raise ValueError("non-finite measurement or estimate")
        ff = 1.0 if self.feedforward else 0.0
        U = self.position_law(ref.position - q[:3], ref.velocity - q_dot[:3],
                              ff * ref.acceleration, est[:3])
        u1, phi_r, theta_r = thrust_vector_to_attitude(U, ref.yaw, self.max_tilt)
        ang, ang_d, ang_dd = self.filter.update((phi_r, theta_r))
        eta_r = np.array([ang[0], ang[1], ref.yaw])
        self.eta_ref = eta_r          # the attitude reference of this step (eq. 35's eta_r)
        eta_r_dot = np.array([ang_d[0], ang_d[1], ref.yaw_rate])
        eta_r_ddot = np.array([ang_dd[0], ang_dd[1], ref.yaw_acceleration])
        # The attitude loop always gets eta_r' and eta_r'': without them the cascade with
        # Table 2 gains diverges (READING.md "Cascade"); the switch is eq. 31's chi_r''.
        tau = self.attitude_law(wrap_angle(eta_r - q[3:]), eta_r_dot - q_dot[3:],
                                eta_r_ddot, q_dot[3:], est[3:])
        return np.array([u1, tau[0], tau[1], tau[2]])

    def position_law(self, e, e_dot, acc_r, est):
        raise NotImplementedError

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        raise NotImplementedError


class RMFC(CascadeController):
    """Revisited MFC, eq. (9), (27), (31): IDA-PBC auxiliary input plus compensation of dF^.

    Position: v = K_ES e + K_DI e' [+ chi_r''], u_a = v + g e3 (= v - F),
              U = (1/m + kappa)^-1 (u_a - dF^_chi).
    Attitude: v likewise, u_a = v + I^-1 𝒞 eta', tau = (I^-1 + kappa)^-1 (u_a - dF^_eta).
    """

    name = "rmfc"

    def __init__(self, model: NominalModel, gains: RMFCGains = None, estimator_mode="aligned", **kw):
        super().__init__(model, **kw)
        self.gains = gains or RMFCGains()
        if estimator_mode not in ("aligned", "literal"):
            raise ConfigError(f"R-MFC estimator mode is 'aligned' or 'literal', got {estimator_mode!r}")
        self.estimator_mode = estimator_mode
        self._b = model.input_gain + self.gains.kappa
        self._g = np.array([0.0, 0.0, model.params.g])

    def position_law(self, e, e_dot, acc_r, est):
        G = self.gains
        v = G.K_ES[:3] * e + G.K_DI[:3] * e_dot + acc_r
        return (v + self._g - est) / self._b[:3]

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        G = self.gains
        v = G.K_ES[3:] * e + G.K_DI[3:] * e_dot + acc_r
        u_a = v - self.model.drift(np.concatenate((np.zeros(3), eta_dot)))[3:]
        return (u_a - est) / self._b[3:]


class MFC(CascadeController):
    """Classic model-free control, iPD (ref. [5], eq. 11 with K_I = 0 and READING.md's sign):
    u = (-F^ + q_r'' + K_P e + K_D e') / alpha per axis, alpha = Bc by default."""

    name = "mfc"

    def __init__(self, model: NominalModel, gains: MFCGains = None, estimator_mode="mfc", **kw):
        super().__init__(model, **kw)
        self.gains = gains or MFCGains()
        if estimator_mode not in ("mfc", "mfc_literal"):
            raise ConfigError(f"MFC estimator mode is 'mfc' or 'mfc_literal', got {estimator_mode!r}")
        self.estimator_mode = estimator_mode
        self.alpha = model.input_gain if self.gains.alpha is None else self.gains.alpha

    def position_law(self, e, e_dot, acc_r, est):
        G = self.gains
        return (-est + acc_r + G.K_P[:3] * e + G.K_D[:3] * e_dot) / self.alpha[:3]

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        G = self.gains
        return (-est + acc_r + G.K_P[3:] * e + G.K_D[3:] * e_dot) / self.alpha[3:]


class Backstepping(CascadeController):
    """Backstepping on the nominal model, no estimator (READING.md "Baselines").

    Per channel: z1 = q_d - q, z2 = q' - q_d' - a1 z1,
    a = z1 + q_d'' - a1 (z2 + a1 z1) - a2 z2; position U = m (a + g e3), attitude
    tau = I a + 𝒞 eta'. Its closed loop is z1' = -a1 z1 - z2, z2' = z1 - a2 z2.
    """

    name = "bs"

    def __init__(self, model: NominalModel, gains: BSGains = None, **kw):
        super().__init__(model, **kw)
        self.gains = gains or BSGains()
        self._mass = np.diag(model.mass_matrix)
        self._g = np.array([0.0, 0.0, model.params.g])

    def _accel(self, sl, e, e_dot, acc_r):
        a1, a2 = self.gains.a1[sl], self.gains.a2[sl]
        z1 = e
        z2 = -e_dot - a1 * z1
        return z1 + acc_r - a1 * (z2 + a1 * z1) - a2 * z2

    def position_law(self, e, e_dot, acc_r, est):
        return self._mass[:3] * (self._accel(slice(0, 3), e, e_dot, acc_r) + self._g)

    def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
        a = self._accel(slice(3, 6), e, e_dot, acc_r)
        return self._mass[3:] * a + self.model.coriolis(eta_dot)


CONTROLLERS = {"rmfc": RMFC, "mfc": MFC, "bs": Backstepping}
GAINS = {"rmfc": RMFCGains, "mfc": MFCGains, "bs": BSGains}
