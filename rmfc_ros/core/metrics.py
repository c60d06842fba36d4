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
"""Table 3's metrics (docs/paper/READING.md "Metrics") and eq. (35)'s GA fitness.

ISE  = int_0^tf (ex^2 + ey^2 + ez^2) dt on the TRUE position, trapezoidal rule on the
       samples (t_k, e_k);
ISCI = int_0^tf u1^2 dt with u1 held over each period (ZOH): sum_k u1_k^2 (t_{k+1} - t_k).
       Table 3's values (~716-729 for 40 s near hover; (m g)^2 40 = 708) only fit the
       square, although the paper prints u1.
fitness (eq. 35) = 1/(tf - ti) int (|chi_r - chi|^2 + |eta_r - eta|^2) dt.
The loss rule (the tables' and rmfc score's): a flight whose RMS position error
sqrt(ISE / seconds) exceeds LOST_RMS_M has not tracked the paper's 2 m steps.
"""
from __future__ import annotations

import numpy as np

LOST_RMS_M = 1.0     # [m] RMS position error beyond which a flight that flew on counts as lost


def rms_error(ise_value: float, seconds: float) -> float:
    """The RMS position error [m] of a flight of `seconds` [s] with ISE ise_value [m^2 s]."""
    return float(np.sqrt(max(ise_value, 0.0) / seconds)) if seconds > 0 else float("inf")


def _trapz(y: np.ndarray, t: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def ise(t, position, reference) -> float:
    """t (n,) [s]; position, reference (n, 3) [m] -> ISE [m^2 s]."""
    t = np.asarray(t, float)
    e = np.asarray(reference, float) - np.asarray(position, float)
    return _trapz(np.sum(e * e, axis=1), t)


def isci(t, u1) -> float:
    """t (n,) [s]; u1 (n,) [N] held from t_k to t_{k+1} -> ISCI [N^2 s] (the last sample,
    never applied, does not count)."""
    t = np.asarray(t, float)
    u1 = np.asarray(u1, float)
    return float(np.sum(u1[:-1] ** 2 * np.diff(t)))


def fitness(t, q, q_ref) -> float:
    """Eq. (35): time-averaged squared error of (chi, eta), q and q_ref (n, 6)."""
    t = np.asarray(t, float)
    e = np.asarray(q_ref, float) - np.asarray(q, float)
    return _trapz(np.sum(e * e, axis=1), t) / (t[-1] - t[0])
