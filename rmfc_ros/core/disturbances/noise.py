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
"""Sensor noise (scenario key `noise`): eq. (37) on the pose, and optionally on the
velocity and the body rates."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import ConfigError, require_nonnegative

DISTRIBUTIONS = ("uniform", "normal")


@dataclass
class SensorNoise:
    """measured = true + n. amplitude: Nc of eq. (37) [m and rad] on position and Euler
    angles; velocity [m/s] (world) and rates [rad/s] (body) likewise. distribution
    `uniform`: n = a rand(.) with rand on [0, 1) as Matlab's (biased, mean a/2, the paper's
    reading, docs/paper/READING.md); `normal`: n ~ N(0, a^2). Seeded by the scenario's seed (plus
    `seed`); the pose draws come first, so a pose-only noise is the stream it always was."""

    KEY = "noise"
    KIND = "sensor"
    EXAMPLE = {"amplitude": 0.005, "velocity": 0.02, "rates": 0.01}   # the contract flights' (test_registries)
    amplitude: float = 0.0
    velocity: float = 0.0
    rates: float = 0.0
    distribution: str = "uniform"
    seed: int = 0
    _scenario_seed: int = 0

    def __post_init__(self):
        for k in ("amplitude", "velocity", "rates"):
            require_nonnegative(f"noise.{k}", getattr(self, k))
        if self.distribution not in DISTRIBUTIONS:
            raise ConfigError(f"noise.distribution must be one of {DISTRIBUTIONS}, got {self.distribution!r}")
        self.reset()

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "SensorNoise":
        return cls(**params_from_dict(cls, d, "noise"), _scenario_seed=seed)

    def reset(self) -> None:
        self.rng = np.random.default_rng(int(self._scenario_seed) + int(self.seed))

    def _draw(self, a: float, n: int) -> np.ndarray:
        if self.distribution == "uniform":
            return a * self.rng.random(n)
        return a * self.rng.standard_normal(n)

    def sample(self) -> np.ndarray:
        """Noise to add to (x, y, z, phi, theta, psi), shape (6,)."""
        if self.amplitude == 0.0:
            return np.zeros(6)
        return self._draw(self.amplitude, 6)

    def measure(self, position, eta, v_world, omega):
        n = self.sample()
        if n.any():
            position, eta = position + n[:3], eta + n[3:]
        if self.velocity > 0.0:
            v_world = v_world + self._draw(self.velocity, 3)
        if self.rates > 0.0:
            omega = omega + self._draw(self.rates, 3)
        return position, eta, v_world, omega


class NoiseBatch:
    """N sensor noises, each drawing from its own generator in the order the scalar one
    does (pose 6, velocity 3, rates 3 per sample, the zero amplitudes skipped), K samples
    at a time: a generator's block of K draws is its K successive draws."""

    K = 256

    def __init__(self, items: list[SensorNoise]):
        self.items = items
        self.amp = np.array([[s.amplitude, s.velocity, s.rates] for s in items])
        self.width = [6 * (a > 0) + 3 * (v > 0) + 3 * (r > 0) for a, v, r in self.amp]
        self.buf, self.i = None, self.K

    def _refill(self) -> None:
        n = len(self.items)
        buf = np.zeros((n, self.K, 12))
        for j, s in enumerate(self.items):
            w = self.width[j]
            if not w:
                continue
            d = s.rng.random((self.K, w)) if s.distribution == "uniform" else s.rng.standard_normal((self.K, w))
            col = 0
            for _part, (lo, hi), amp in ((0, (0, 6), s.amplitude), (1, (6, 9), s.velocity), (2, (9, 12), s.rates)):
                if amp > 0:
                    buf[j, :, lo:hi] = amp * d[:, col:col + hi - lo]
                    col += hi - lo
        self.buf, self.i = buf, 0

    def measure(self, position, eta, v_world, omega):
        if self.i >= self.K:
            self._refill()
        n = self.buf[:, self.i]
        self.i += 1
        return position + n[:, :3], eta + n[:, 3:6], v_world + n[:, 6:9], omega + n[:, 9:12]


SensorNoise.batch = staticmethod(NoiseBatch)
