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
"""Dryden turbulence (scenario key `turbulence`), MIL-F-8785C's spectra and low-altitude
scales, as air velocity: the vehicle's friction acts on the velocity relative to it.

Spectra (tau = L / V, V the airspeed that convects the frozen turbulence field):
    H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + tau_u s)
    H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) tau_v s) / (1 + tau_v s)^2, H_w likewise.
Low altitude, h in ft (10 <= h <= 1000; below 10 ft the 10 ft values, a choice: a
quadrotor at 2 m is under the model's floor): L_w = h, L_u = L_v = h / (0.177 +
0.000823 h)^1.2, sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
MIL-HDBK-1797 writes the same spectra with L_v = L_u / 2 and L_w = h / 2 and 2 L in place
of L in H_v and H_w: dryden_scales(..., standard="1797") gives its lengths, which give
the same filters.
Each filter is realised in state space and discretised exactly (Van Loan) on a grid of
`step` seconds, its gain set so that the stationary standard deviation is sigma; the
state starts from its stationary distribution. Between grid points the velocity is
interpolated linearly. u lies along the mean wind's horizontal direction (x if none),
v to its left, w up. Seeded: the same seed gives the same field.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import cholesky, expm, solve_continuous_lyapunov

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive, require_vector

FT = 0.3048   # m
CHUNK = 4096  # grid points generated at a time


def dryden_scales(w20: float, altitude: float, standard: str = "8785c") -> tuple[np.ndarray, np.ndarray]:
    """(sigma_uvw [m/s], L_uvw [m]) for the wind speed at 20 ft w20 [m/s], altitude [m], in
    the convention of MIL-F-8785C (what the filters here take) or of MIL-HDBK-1797."""
    if standard not in ("8785c", "1797"):
        raise ConfigError(f"Dryden scales are MIL-F-8785C's ('8785c') or MIL-HDBK-1797's ('1797'), got {standard!r}")
    h = min(max(altitude / FT, 10.0), 1000.0)
    k = 0.177 + 0.000823 * h
    sw = 0.1 * w20
    su = sw / k ** 0.4
    Lu = h / k ** 1.2 * FT
    if standard == "1797":
        return np.array([su, su, sw]), np.array([Lu, Lu / 2, h * FT / 2])
    return np.array([su, su, sw]), np.array([Lu, Lu, h * FT])


def _filter(order: int, tau: float, sigma: float, step: float):
    """(Ad, chol(Qd), C, P0 chol) of one component's shaping filter at grid `step`."""
    if order == 1:
        A, B, C = np.array([[-1.0 / tau]]), np.array([[1.0]]), np.array([[1.0]])
    else:
        A = np.array([[0.0, 1.0], [-1.0 / tau ** 2, -2.0 / tau]])
        B = np.array([[0.0], [1.0]])
        C = np.array([[1.0 / tau ** 2, math.sqrt(3.0) / tau]])
    P = solve_continuous_lyapunov(A, -B @ B.T)
    C = C * (sigma / math.sqrt((C @ P @ C.T).item())) if sigma > 0 else C * 0.0
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -A, B @ B.T, A.T
    E = expm(M * step)
    Ad = E[n:, n:].T
    Qd = Ad @ E[:n, n:]
    return Ad, cholesky(0.5 * (Qd + Qd.T) + 1e-300 * np.eye(n), lower=True), C, cholesky(P, lower=True)


@dataclass
class DrydenTurbulence:
    """w20 [m/s]: wind speed at 20 ft (MIL-F-8785C: light 7.7, moderate 15.4, severe 23.1);
    altitude [m]; mean_wind (3,) [m/s], added to the turbulence; airspeed [m/s] for the
    time scales, 0 = |mean_wind| with a floor of 1 m/s; step [s] of the grid; seed offset."""

    KEY = "turbulence"
    KIND = "air"
    EXAMPLE = {"w20": 15.4, "mean_wind": [2.0, 1.0, 0.0]}   # the contract flights' parameters (test_registries)
    w20: float = 7.7
    altitude: float = 2.0
    mean_wind: tuple = (0.0, 0.0, 0.0)
    airspeed: float = 0.0
    step: float = 0.0025
    seed: int = 0
    _scenario_seed: int = 0

    def __post_init__(self):
        require_nonnegative("turbulence.w20", self.w20)
        require_positive("turbulence.altitude", self.altitude)
        self.mean = np.array(require_vector("turbulence.mean_wind", self.mean_wind, 3))
        require_nonnegative("turbulence.airspeed", self.airspeed)
        require_positive("turbulence.step", self.step)
        V = self.airspeed or max(float(np.linalg.norm(self.mean)), 1.0)
        self.sigma, self.L = dryden_scales(self.w20, self.altitude)
        self.filters = [_filter(1 if i == 0 else 2, self.L[i] / V, self.sigma[i], self.step)
                        for i in range(3)]
        heading = math.atan2(self.mean[1], self.mean[0]) if np.linalg.norm(self.mean[:2]) > 0 else 0.0
        c, s = math.cos(heading), math.sin(heading)
        self.axes = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])   # (u, v, w) -> world
        self.rng = np.random.default_rng([int(self._scenario_seed), int(self.seed), 0xD17])
        self.states = [Lp @ self.rng.standard_normal(Lp.shape[0]) for _, _, _, Lp in self.filters]
        self.grid = np.zeros((0, 3))

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "DrydenTurbulence":
        return cls(**params_from_dict(cls, d, "turbulence"), _scenario_seed=seed)

    def _extend(self, upto: int) -> None:
        while len(self.grid) <= upto:
            out = np.zeros((CHUNK, 3))
            for i, (Ad, Lq, C, _) in enumerate(self.filters):
                x = self.states[i]
                noise = self.rng.standard_normal((CHUNK, Ad.shape[0])) @ Lq.T
                for k in range(CHUNK):
                    out[k, i] = (C @ x)[0]
                    x = Ad @ x + noise[k]
                self.states[i] = x
            self.grid = np.vstack((self.grid, out @ self.axes.T))

    def gust(self, t: float) -> np.ndarray:
        """The turbulent part of the air velocity (3,) [m/s] at t >= 0."""
        f = max(t, 0.0) / self.step
        i = int(f)
        self._extend(i + 1)
        a = f - i
        return (1.0 - a) * self.grid[i] + a * self.grid[i + 1]

    def air(self, t: float):
        g = self.gust(t)
        return (self.mean[0] + g[0], self.mean[1] + g[1], self.mean[2] + g[2])


class TurbulenceBatch:
    """N Dryden fields (one per vehicle, each its own filters and generator, drawn in the
    scalar order), the recursion vectorised over the vehicles; only the current and the
    next chunk of the grid are kept (N x 2 CHUNK x 3 floats). air(t) -> (N, 3)."""

    def __init__(self, items: list[DrydenTurbulence]):
        if len({d.step for d in items}) != 1:
            raise ConfigError("a batch of turbulence fields must share `step`")
        self.items, self.step = items, items[0].step
        self.mean = np.array([d.mean for d in items])
        self.axes = np.array([d.axes for d in items])                       # (N, 3, 3)
        self.Ad = [np.array([d.filters[i][0] for d in items]) for i in range(3)]
        self.Lq = [np.array([d.filters[i][1] for d in items]) for i in range(3)]
        self.C = [np.array([d.filters[i][2][0] for d in items]) for i in range(3)]
        self.x = [np.array([d.states[i] for d in items]) for i in range(3)]
        self.base, self.grid = 0, np.zeros((len(items), 0, 3))

    def _chunk(self) -> np.ndarray:
        n = len(self.items)
        out = np.zeros((n, CHUNK, 3))
        for i in range(3):
            noise = np.array([d.rng.standard_normal((CHUNK, self.Ad[i].shape[1])) for d in self.items])
            noise = np.einsum("nkj,nij->nki", noise, self.Lq[i])
            x, Ad, C = self.x[i], self.Ad[i], self.C[i]
            for k in range(CHUNK):
                out[:, k, i] = np.einsum("nj,nj->n", C, x)
                x = np.einsum("nij,nj->ni", Ad, x) + noise[:, k]
            self.x[i] = x
        return np.einsum("nki,nji->nkj", out, self.axes)

    def gust(self, t: float) -> np.ndarray:
        f = max(t, 0.0) / self.step
        i = int(f)
        while self.base + self.grid.shape[1] <= i + 1:
            if self.grid.shape[1] >= 2 * CHUNK:
                self.grid, self.base = self.grid[:, CHUNK:], self.base + CHUNK
            self.grid = np.concatenate((self.grid, self._chunk()), 1)
        a = f - i
        j = i - self.base
        return (1.0 - a) * self.grid[:, j] + a * self.grid[:, j + 1]

    def air(self, t: float) -> np.ndarray:
        return self.mean + self.gust(t)


DrydenTurbulence.batch = staticmethod(TurbulenceBatch)
