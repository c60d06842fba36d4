"""Eq. (38) of the paper: a wind gust as an acceleration, scenario key `wind`."""
from __future__ import annotations

import math
from dataclasses import dataclass

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import ConfigError, require_finite, require_vector


@dataclass
class WindGust:
    """The same acceleration a(t) [m/s^2] on x, y, z for t_start < t <= t_end,

        a(t) = sum_i A_i sin(pi (t - t_ref) / P_i),  A = (0.8, 0.4, 0.08, 0.056),
                                                     P = (31, 7, 2, 11) s, t_ref = 30 s,
    times a per-axis sign. Only z sign -1 (the gust lifts) reproduces Table 3's ISCI drop.
    """

    KEY = "wind"
    KIND = "acceleration"
    t_start: float = 10.0
    t_end: float = 30.0
    t_ref: float = 30.0
    amplitudes: tuple = (0.8, 0.4, 0.08, 0.056)
    periods: tuple = (31.0, 7.0, 2.0, 11.0)
    axis_sign: tuple = (1.0, 1.0, -1.0)

    def __post_init__(self):
        self.t_start = require_finite("wind.t_start", self.t_start)
        self.t_end = require_finite("wind.t_end", self.t_end)
        self.t_ref = require_finite("wind.t_ref", self.t_ref)
        n = len(self.amplitudes) if hasattr(self.amplitudes, "__len__") else 1
        self.terms = list(zip(require_vector("wind.amplitudes", self.amplitudes, n),
                              require_vector("wind.periods", self.periods, n)))
        if any(P == 0 for _, P in self.terms):
            raise ConfigError("wind.periods must not be 0")
        self.sign = require_vector("wind.axis_sign", self.axis_sign, 3)

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "WindGust":
        return cls(**params_from_dict(cls, d, "wind"))

    def magnitude(self, t: float) -> float:
        if not (self.t_start < t <= self.t_end):
            return 0.0
        return sum(A * math.sin(math.pi * (t - self.t_ref) / P) for A, P in self.terms)

    def accel(self, t: float):
        a = self.magnitude(t)
        return a * self.sign[0], a * self.sign[1], a * self.sign[2]
