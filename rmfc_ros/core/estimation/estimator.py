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
"""On-line estimate of the unknown dynamics: R-MFC's dF^ (eq. 8) or classic MFC's F^.

Per control step k (Ts apart) the estimator takes the measured q_k, q'_k and the wrench
(u1 [N], u2, u3, u4 [N m]) commanded over the last period, and returns a generalized
acceleration [m/s^2, rad/s^2], shape (6,). The generalized input u_{k-1} of eq. (6) it
uses is the force actually applied, u1 R(eta) e3 with the measured attitude (docs/paper/READING.md),
R(eta) e3 averaged over the period's two ends since the vehicle turns during it (a
choice: it halves the half-sample lag of using eta_{k-1} alone), and the torques.

Modes (docs/paper/READING.md, "The R-MFC law"):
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
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive, require_vector

MODES = ("aligned", "literal", "mfc", "mfc_literal")


def _gains(name, value, check) -> np.ndarray:
    """A (6,) gain vector (a scalar broadcast), or an (N, 6) array of a batch as it is."""
    a = np.asarray(value, float)
    if a.ndim == 2:
        if a.shape[1] != 6 or not np.isfinite(a).all():
            raise ConfigError(f"{name} must be (N, 6) finite numbers")
        return a
    return np.array(require_vector(name, value, 6, check))


class _Rows:
    """The estimate for one group of rows (position or attitude) with its own window."""

    def __init__(self, rows: slice, window: int, Ts: float, batch: int | None = None):
        self.rows = rows
        shape = (rows.stop - rows.start,) if batch is None else (batch, rows.stop - rows.start)
        self.diff = Differentiator(window, Ts, shape)
        self.kernel = known_kernel(window, Ts)     # (N-1,), oldest interval first
        # drift + gain*u of each of the last N-1 intervals, oldest last on the last axis
        self.known = np.zeros(shape + (window - 1,))

    def prime(self, q, known) -> None:
        self.diff.prime(q[..., self.rows])
        self.known[:] = known[..., self.rows, None]

    def update(self, q, known_prev, latest_known, aligned: bool) -> np.ndarray:
        if known_prev is not None:
            self.known[..., :-1] = self.known[..., 1:]
            self.known[..., -1] = known_prev[..., self.rows]
        _, q_ddot = self.diff.update(q[..., self.rows])
        if aligned:
            return q_ddot - self.known @ self.kernel
        return q_ddot - latest_known[..., self.rows]


class DisturbanceEstimator:
    """dF^ (R-MFC) or F^ (MFC) from measured q, q' and the last applied input.

    windows: differentiator samples (odd) for the position rows and the attitude rows.
    Position noise enters the thrust vector and, through the reference angles, the
    attitude loop, so the position rows can take a longer window than the attitude rows.
    """

    def __init__(self, model: NominalModel, Ts: float = 0.01, windows=(11, 11),
                 mode: str = "aligned", kappa=0.0, alpha=None, batch: int | None = None):
        if mode not in MODES:
            raise ConfigError(f"estimator mode must be one of {MODES}, got {mode!r}")
        require_positive("Ts", Ts)
        self.model = model
        self.mode = mode
        self.uses_model = mode in ("aligned", "literal")
        self.aligned = mode in ("aligned", "mfc")
        if self.uses_model:
            kappa = _gains("kappa", kappa, require_nonnegative)
            self.gain = model.input_gain + kappa          # Bc + kappa, diag, (..., 6)
        else:
            self.gain = _gains("alpha", model.input_gain if alpha is None else alpha, require_positive)
        if isinstance(windows, (int, np.integer)):
            windows = (windows, windows)
        self.groups = (_Rows(slice(0, 3), int(windows[0]), Ts, batch),
                       _Rows(slice(3, 6), int(windows[1]), Ts, batch))
        self._drift_prev = None   # F(q_{k-1}, q'_{k-1})
        self._input_prev = None   # gain * u_{k-1}
        self._axis_prev = None    # R(eta_{k-1}) e3
        self._eta_prev = None     # the last unwrapped Euler angles [rad]

    def _drift(self, q_dot) -> np.ndarray:
        return self.model.drift(q_dot) if self.uses_model else np.zeros(np.shape(q_dot))

    def applied_input(self, wrench, axis_prev, axis_now) -> np.ndarray:
        """u of eq. (6), shape (6,), for a wrench held while the thrust axis R(eta) e3 went
        from axis_prev to axis_now."""
        return generalized_input(wrench, 0.5 * (axis_prev + axis_now))

    def update(self, q, q_dot, wrench_prev=None) -> np.ndarray:
        """Estimate at step k. wrench_prev: (u1, u2, u3, u4) held over [t_{k-1}, t_k); None
        holds the previous input (at the first step: the hover input). Returns (6,), or
        (N, 6) for a batch ((N, 6) q, q_dot, (N, 4) wrench)."""
        q = np.array(q, float)
        if self._eta_prev is not None:
            # odometry wraps the angles to [-pi, pi); a yaw that winds past pi would be a
            # 2 pi step to the differentiator, a spike of q''^ and of the estimate
            q[..., 3:] = self._eta_prev + (q[..., 3:] - self._eta_prev + np.pi) % (2 * np.pi) - np.pi
        self._eta_prev = q[..., 3:].copy()
        axis = thrust_direction(q[..., 3:6])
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
        return np.concatenate([g.update(q, known_prev, latest, self.aligned) for g in self.groups], -1)
