"""On-line estimate of the unknown dynamics: R-MFC's dF^ (eq. 8) or classic MFC's F^.

Per control step k (Ts apart) the estimator takes the measured q_k, q'_k and the wrench
(u1 [N], u2, u3, u4 [N m]) commanded over the last period, and returns a generalized
acceleration [m/s^2, rad/s^2], shape (6,). The generalized input u_{k-1} of eq. (6) it
uses is the force actually applied, u1 R(eta) e3 with the measured attitude (READING.md),
R(eta) e3 averaged over the period's two ends since the vehicle turns during it (a
choice: it halves the half-sample lag of using eta_{k-1} alone), and the torques.

Modes (READING.md, "The R-MFC law"):
- "aligned" (R-MFC default): dF^_k = q''^_k - sum_m d_m [F(q,q') + (Bc+kappa) u]_{k-N+1+m}
  with d the differentiator's kernel for a known ZOH signal (sum d = 1): the known part
  is subtracted with the same delay the differentiator gives q''^, so only dF is delayed.
- "literal" (eq. 8 as printed): dF^_k = q''^_k - F(q_k, q'_k) - (Bc+kappa) u_{k-1}; with it
  R-MFC is exactly iPD with alpha = Bc + kappa (tested), stable only for kappa >> Bc.
- "mfc" (classic, ref. [5]): F^_k = q''^_k - alpha sum_m d_m u_{k-N+1+m}, no model.
- "mfc_literal": F^_k = q''^_k - alpha u_{k-1}.
Before the first input arrives the history holds the nominal hover input: the vehicle
is taken to be at rest in equilibrium before t = 0 (a choice; README "Choices").
"""
from __future__ import annotations

import numpy as np

from rmfc_ros.core.estimation.differentiator import Differentiator, known_kernel
from rmfc_ros.core.model import NominalModel, generalized_input
from rmfc_ros.core.rotations import thrust_direction
from rmfc_ros.core.validation import ConfigError, require_vector, require_nonnegative, require_positive

MODES = ("aligned", "literal", "mfc", "mfc_literal")


class _Rows:
    """The estimate for one group of rows (position or attitude) with its own window."""

    def __init__(self, rows: slice, window: int, Ts: float):
        self.rows = rows
        self.diff = Differentiator(window, Ts, rows.stop - rows.start)
        self.kernel = known_kernel(window, Ts)     # (N-1,), oldest interval first
        # drift + gain*u of each of the last N-1 intervals, oldest first, (N-1, rows)
        self.known = np.zeros((window - 1, rows.stop - rows.start))

    def prime(self, q, known) -> None:
        self.diff.prime(q[self.rows])
        self.known[:] = known[self.rows]

    def update(self, q, known_prev, latest_known, aligned: bool) -> np.ndarray:
        if known_prev is not None:
            self.known[:-1] = self.known[1:]
            self.known[-1] = known_prev[self.rows]
        _, q_ddot = self.diff.update(q[self.rows])
        if aligned:
            return q_ddot - self.kernel @ self.known
        return q_ddot - latest_known[self.rows]


class DisturbanceEstimator:
    """dF^ (R-MFC) or F^ (MFC) from measured q, q' and the last applied input.

    windows: differentiator samples (odd) for the position rows and the attitude rows.
    Position noise enters the thrust vector and, through the reference angles, the
    attitude loop, so the position rows can take a longer window than the attitude rows.
    """

    def __init__(self, model: NominalModel, Ts: float = 0.01, windows=(11, 11),
                 mode: str = "aligned", kappa=0.0, alpha=None):
        if mode not in MODES:
            raise ConfigError(f"estimator mode must be one of {MODES}, got {mode!r}")
        require_positive("Ts", Ts)
        self.model = model
        self.mode = mode
        self.uses_model = mode in ("aligned", "literal")
        self.aligned = mode in ("aligned", "mfc")
        if self.uses_model:
            kappa = np.array(require_vector("kappa", kappa, 6, require_nonnegative))
            self.gain = model.input_gain + kappa          # Bc + kappa, diag, (6,)
        else:
            alpha = model.input_gain if alpha is None else alpha
            self.gain = np.array(require_vector("alpha", alpha, 6, require_positive))
        if isinstance(windows, (int, np.integer)):
            windows = (windows, windows)
        self.groups = (_Rows(slice(0, 3), int(windows[0]), Ts), _Rows(slice(3, 6), int(windows[1]), Ts))
        self._drift_prev = None   # F(q_{k-1}, q'_{k-1})
        self._input_prev = None   # gain * u_{k-1}
        self._axis_prev = None    # R(eta_{k-1}) e3
        self._eta_prev = None     # the last unwrapped Euler angles [rad]

    def _drift(self, q_dot) -> np.ndarray:
        return self.model.drift(q_dot) if self.uses_model else np.zeros(6)

    def applied_input(self, wrench, axis_prev, axis_now) -> np.ndarray:
        """u of eq. (6), shape (6,), for a wrench held while the thrust axis R(eta) e3 went
        from axis_prev to axis_now."""
        return generalized_input(wrench, 0.5 * (axis_prev + axis_now))

    def update(self, q, q_dot, wrench_prev=None) -> np.ndarray:
        """Estimate at step k. wrench_prev: (u1, u2, u3, u4) held over [t_{k-1}, t_k); None
        holds the previous input (at the first step: the hover input). Returns (6,)."""
        q = np.array(q, float)
        if self._eta_prev is not None:
            # odometry wraps the angles to [-pi, pi); a yaw that winds past pi would be a
            # 2 pi step to the differentiator, a spike of q''^ and of the estimate
            q[3:] = self._eta_prev + (q[3:] - self._eta_prev + np.pi) % (2 * np.pi) - np.pi
        self._eta_prev = q[3:].copy()
        axis = thrust_direction(q[3:6])
        drift = self._drift(q_dot)
        known_prev = None
        if self._drift_prev is None:
            hover = drift + self.gain * self.model.hover_input()
            for g in self.groups:
                g.prime(q, hover)
            self._input_prev = self.gain * self.model.hover_input()
        else:
            if wrench_prev is not None:
                self._input_prev = self.gain * self.applied_input(
                    np.asarray(wrench_prev, float), self._axis_prev, axis)
            known_prev = self._drift_prev + self._input_prev
        latest = drift + self._input_prev     # eq. 8 as printed: F now, input of last period
        self._drift_prev, self._axis_prev = drift, axis
        return np.concatenate([g.update(q, known_prev, latest, self.aligned) for g in self.groups])
