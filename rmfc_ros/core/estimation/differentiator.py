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
"""Streaming algebraic (Mboup-Join-Fliess) differentiator of sampled q, refs [5], [10].

The minimal algebraic estimator of a second derivative equals the second derivative of
a least-squares quadratic fit over a sliding window (a Savitzky-Golay FIR filter):
window N = 2h + 1 samples, Ts [s] apart, weights

    w_j = 30 (3 j^2 - h(h+1)) / (Ts^2 h(h+1)(2h+1)(2h-1)(2h+3)),   j = -h..h

estimating q'' at the window centre: exact on cubics with a delay of h Ts, noise gain
about sqrt(720) / (Ts^2 N^2.5). `known_kernel` gives the weights that the same filter puts
on a zero-order-held acceleration over the window's N-1 intervals (they sum to 1): the
discrete form of the continuous MFC estimator of docs/paper/READING.md, used by the estimator to
time-align what it already knows.
"""
from __future__ import annotations

import numpy as np

from rmfc_ros.core.validation import ConfigError, require_positive


# The closed forms below are scipy.signal.savgol_coeffs(window, 2, deriv, delta=Ts,
# use="dot") (test_differentiator_estimator checks them against it): importing
# scipy.signal cost every node process and `rmfc` command about 1 s of start-up.
def second_derivative_weights(window: int, Ts: float) -> np.ndarray:
    """w, shape (window,), oldest sample first: q''(t_k - h Ts) ~= w @ q[k-N+1 .. k]
    (the module docstring's formula)."""
    _check_window(window)
    h = (window - 1) // 2
    j = np.arange(-h, h + 1, dtype=float)
    return 30.0 * (3.0 * j ** 2 - h * (h + 1)) / (Ts ** 2 * h * (h + 1) * (2 * h + 1) * (2 * h - 1) * (2 * h + 3))


def first_derivative_weights(window: int, Ts: float) -> np.ndarray:
    """Weights, shape (window,), of q'(t_k - h Ts) from a quadratic fit (oldest first):
    w_j = 3 j / (Ts h (h+1) (2h+1)), j = -h..h (the slope of the fit; its quadratic term
    is even in j and adds nothing)."""
    _check_window(window)
    h = (window - 1) // 2
    j = np.arange(-h, h + 1, dtype=float)
    return 3.0 * j / (Ts * h * (h + 1) * (2 * h + 1))


def known_kernel(window: int, Ts: float) -> np.ndarray:
    """d, shape (window-1,): w @ q == d @ a for q driven by a ZOH acceleration a.

    a[m] is the acceleration held over interval m (samples m -> m+1 of the window). Found by
    deconvolving w by the second difference (w = conv(c, [1,-2,1]) / Ts^2), then
    d[m] = (c[m-1] + c[m]) / 2 since a second difference of a ZOH-driven signal is the mean
    of its two intervals' accelerations.
    """
    w = second_derivative_weights(window, Ts) * Ts * Ts
    c = np.zeros(window - 2)
    for j in range(window - 2):
        c[j] = w[j] + (2.0 * c[j - 1] if j >= 1 else 0.0) - (c[j - 2] if j >= 2 else 0.0)
    padded = np.concatenate(([0.0], c, [0.0]))
    return 0.5 * (padded[:-1] + padded[1:])


def _check_window(window: int) -> None:
    if not isinstance(window, (int, np.integer)) or window < 5 or window % 2 == 0:
        raise ConfigError(f"differentiator window must be an odd integer >= 5, got {window!r}")


class Differentiator:
    """Sliding-window estimate of q' and q'' (both at the window centre, delay h Ts).

    update(q) takes one sample, shape (n,) (or (N, n) for a batch: n = (N, rows)), and
    returns (q_dot_hat, q_ddot_hat) of the same shape. `prime(q)` fills the window with one
    sample (the vehicle was at rest before it). The window is the last axis of the buffer.
    """

    def __init__(self, window: int, Ts: float, n=6):
        require_positive("Ts", Ts)
        self.window = int(window)
        self.w2 = second_derivative_weights(window, Ts)
        self.w1 = first_derivative_weights(window, Ts)
        self.delay = (window // 2) * Ts
        self._buf = np.zeros(tuple(np.atleast_1d(n)) + (window,))
        self._primed = False

    def prime(self, q) -> None:
        self._buf[:] = np.asarray(q, float)[..., None]
        self._primed = True

    def update(self, q) -> tuple[np.ndarray, np.ndarray]:
        if not self._primed:
            self.prime(q)
        buf = self._buf
        buf[..., :-1] = buf[..., 1:]
        buf[..., -1] = q
        return buf @ self.w1, buf @ self.w2
