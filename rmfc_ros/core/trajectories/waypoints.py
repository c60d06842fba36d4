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
"""Waypoints joined by minimum-snap polynomials (Mellinger & Kumar, ICRA 2011), per axis
and for the yaw, with fixed segment times.

Each segment is a degree-7 polynomial in tau = (t - t_i) / T_i. The minimiser of the
integral of the squared snap with the waypoints fixed is a degree-7 spline whose
derivatives 1..6 are continuous at interior waypoints (the Euler-Lagrange conditions of
the problem), so with rest (derivatives 1..3 zero) at both ends the 8 M coefficients of
M segments are one square linear system: 2 M positions, 6 end conditions, 6 (M - 1)
continuity conditions. Derivatives are analytic up to snap (derivatives(t, 4)).
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.trajectories.base import Reference, Trajectory
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive, require_vector

DEG = 7
NC = DEG + 1


def _dcoef(k: int, tau: float) -> np.ndarray:
    """d^k/dtau^k of (1, tau, ..., tau^7) at tau, shape (8,)."""
    out = np.zeros(NC)
    for j in range(k, NC):
        out[j] = math.factorial(j) / math.factorial(j - k) * tau ** (j - k)
    return out


def min_snap(points: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Coefficients (M, 8, D) of the minimum-snap spline through points (M + 1, D) with
    segment durations times (M,) [s], at rest at both ends."""
    M = len(times)
    A = np.zeros((NC * M, NC * M))
    b = np.zeros((NC * M, points.shape[1]))
    r = 0
    for i in range(M):
        A[r, NC * i:NC * (i + 1)] = _dcoef(0, 0.0)
        b[r] = points[i]
        A[r + 1, NC * i:NC * (i + 1)] = _dcoef(0, 1.0)
        b[r + 1] = points[i + 1]
        r += 2
    for k in (1, 2, 3):
        A[r, 0:NC] = _dcoef(k, 0.0) / times[0] ** k
        A[r + 1, NC * (M - 1):] = _dcoef(k, 1.0) / times[-1] ** k
        r += 2
    for i in range(M - 1):
        for k in range(1, 7):
            A[r, NC * i:NC * (i + 1)] = _dcoef(k, 1.0) / times[i] ** k
            A[r, NC * (i + 1):NC * (i + 2)] = -_dcoef(k, 0.0) / times[i + 1] ** k
            r += 1
    return np.linalg.solve(A, b).reshape(M, NC, points.shape[1])


@dataclass(frozen=True)
class WaypointsTrajectory(Trajectory):
    """points [[x, y, z], ...] [m] (the origin is put first if they do not start there);
    yaw: one angle [rad] per point, or empty for 0; segment durations `times` [s], or
    from the average `speed` [m/s] (at least `min_segment` [s] each); `hold` [s] at the
    last point. duration: the segments plus the hold."""

    KIND = "waypoints"
    points: tuple = ((0.0, 0.0, 0.0), (1.0, 0.0, 1.0), (1.0, 1.0, 1.5), (0.0, 1.0, 1.0), (0.0, 0.0, 1.0))
    yaw: tuple = ()
    times: tuple = ()
    speed: float = 0.5
    min_segment: float = 1.0
    hold: float = 5.0
    duration: float = 0.0

    def __post_init__(self):
        pts = [require_vector(f"waypoints.points[{i}]", p, 3) for i, p in enumerate(self.points)]
        if pts and any(abs(v) > 0 for v in pts[0]):
            pts.insert(0, [0.0, 0.0, 0.0])
        if len(pts) < 2:
            raise ConfigError("waypoints.points must hold at least one point besides the origin")
        require_positive("waypoints.speed", self.speed)
        require_positive("waypoints.min_segment", self.min_segment)
        require_nonnegative("waypoints.hold", self.hold)
        P = np.array(pts)
        if self.times:
            T = np.array(require_vector("waypoints.times", self.times, len(P) - 1, require_positive))
        else:
            T = np.maximum(np.linalg.norm(np.diff(P, axis=0), axis=1) / self.speed, self.min_segment)
        yaw = list(self.yaw)
        if yaw and len(yaw) != len(self.points):
            raise ConfigError(f"waypoints.yaw must have one angle per point ({len(self.points)}), got {len(yaw)}")
        if yaw and len(pts) > len(self.points):
            yaw.insert(0, 0.0)
        Y = np.array(require_vector("waypoints.yaw", yaw, len(yaw)) if yaw else [0.0] * len(P))
        object.__setattr__(self, "_T", T)
        object.__setattr__(self, "_t0", np.concatenate(([0.0], np.cumsum(T))))
        object.__setattr__(self, "_coef", min_snap(np.column_stack((P, Y)), T))
        if not self.duration:
            object.__setattr__(self, "duration", float(self._t0[-1] + self.hold))

    def derivatives(self, t: float, order: int = 4) -> np.ndarray:
        """(order + 1, 4): position, velocity, ... of (x, y, z, yaw) at t [s]."""
        t = min(max(t, 0.0), float(self._t0[-1]))
        i = min(bisect.bisect_right(self._t0, t) - 1, len(self._T) - 1)
        T = self._T[i]
        tau = (t - self._t0[i]) / T
        return np.array([_dcoef(k, tau) @ self._coef[i] / T ** k for k in range(order + 1)])

    def sample(self, t: float) -> Reference:
        d = self.derivatives(t, 2)
        if t >= self._t0[-1]:
            d[1:] = 0.0
        return Reference(t, d[0, :3], d[1, :3], d[2, :3], float(d[0, 3]), float(d[1, 3]), float(d[2, 3]))
