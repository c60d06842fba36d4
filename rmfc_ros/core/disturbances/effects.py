"""Scenario effects the simulator applies (READING.md "Scenarios"): wind gust, sensor noise."""
from __future__ import annotations

import math

import numpy as np

from rmfc_ros.core.validation import require_finite, require_nonnegative, require_vector


class WindGust:
    """Eq. (38): the same acceleration a(t) [m/s^2] on x, y, z for t_start < t <= t_end,

        a(t) = sum_i A_i sin(pi (t - t_ref) / P_i),  A = (0.8, 0.4, 0.08, 0.056),
                                                     P = (31, 7, 2, 11) s, t_ref = 30 s,
    times a per-axis sign. Only z sign -1 (the gust lifts) reproduces Table 3's ISCI drop.
    __call__(t) -> (ax, ay, az).
    """

    def __init__(self, t_start=10.0, t_end=30.0, t_ref=30.0, amplitudes=(0.8, 0.4, 0.08, 0.056),
                 periods=(31.0, 7.0, 2.0, 11.0), axis_sign=(1.0, 1.0, -1.0)):
        self.t_start = require_finite("wind.t_start", t_start)
        self.t_end = require_finite("wind.t_end", t_end)
        self.t_ref = require_finite("wind.t_ref", t_ref)
        self.terms = list(zip(require_vector("wind.amplitudes", amplitudes, len(amplitudes)),
                              require_vector("wind.periods", periods, len(amplitudes))))
        self.sign = require_vector("wind.axis_sign", axis_sign, 3)

    def magnitude(self, t: float) -> float:
        if not (self.t_start < t <= self.t_end):
            return 0.0
        return sum(A * math.sin(math.pi * (t - self.t_ref) / P) for A, P in self.terms)

    def __call__(self, t: float):
        a = self.magnitude(t)
        return a * self.sign[0], a * self.sign[1], a * self.sign[2]


class SensorNoise:
    """Eq. (37): measured q = true q + Nc rand(.) on position and Euler angles, with
    rand uniform on [0, 1) as Matlab's (biased: mean Nc/2). Seeded, reproducible."""

    def __init__(self, amplitude: float = 0.0, seed: int = 0):
        self.amplitude = require_nonnegative("noise.amplitude", amplitude)
        self.rng = np.random.default_rng(int(seed))

    def sample(self) -> np.ndarray:
        """Noise to add to (x, y, z, phi, theta, psi), shape (6,)."""
        if self.amplitude == 0.0:
            return np.zeros(6)
        return self.amplitude * self.rng.random(6)
