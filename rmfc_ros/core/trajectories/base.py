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
"""The trajectory template, the reference sample, and the smooth phase shared by the
closed curves.

A trajectory is a frozen dataclass with a class attribute KIND (its registry name), a
field `duration` [s] (how long a flight of it lasts), and sample(t) -> Reference; its
fields are its YAML parameters (from_dict checks them key by key). World frame ENU, z
up; every trajectory starts at the origin at rest, where the vehicle starts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from rmfc_ros.core.validation import ConfigError


@dataclass(frozen=True)
class Reference:
    """One reference sample: position [m], velocity [m/s], acceleration [m/s^2] in the
    world (ENU), each shape (3,), and yaw psi_r [rad] (unwrapped: it may wind past pi)
    with its rate and acceleration."""

    t: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    yaw: float = 0.0
    yaw_rate: float = 0.0
    yaw_acceleration: float = 0.0


class Trajectory:
    """Template: subclasses are frozen dataclasses with KIND, `duration` and sample()."""

    KIND = ""
    duration: float

    def sample(self, t: float) -> Reference:
        raise NotImplementedError

    @classmethod
    def from_dict(cls, d: dict | None):
        d = dict(d or {})
        names = [f.name for f in fields(cls)]
        unknown = sorted(set(d) - set(names))
        if unknown:
            raise ConfigError(f"trajectory {cls.KIND}: unknown key {unknown[0]!r}; expected one of {names}")
        for f in fields(cls):
            if f.name in d and isinstance(d[f.name], list):
                d[f.name] = tuple(tuple(v) if isinstance(v, list) else v for v in d[f.name])
        try:
            return cls(**d)
        except TypeError as e:
            raise ConfigError(f"trajectory {cls.KIND}: {e}") from None


def smooth_step(t: float, t1: float, T: float, Lr: float) -> tuple[float, float, float]:
    """Eq. (36)'s step: (sigma, sigma', sigma'') of a rise of Lr [m] over T [s] from t1,
    s = (t - t1)/T in (0, 1], D = s^5 + (1-s)^5:
        sigma  = Lr s^5 / D,   sigma' = (Lr/T) 5 s^4 (1-s)^4 / D^2
        sigma''= (Lr/T^2) 10 s^3 (1-s)^3 [2(1-2s) D - 5 s(1-s)(s^4 - (1-s)^4)] / D^3.
    Outside the rise: (0, 0, 0) before t1, (Lr, 0, 0) after t1 + T.
    """
    if t <= t1:
        return 0.0, 0.0, 0.0
    if t >= t1 + T:
        return Lr, 0.0, 0.0
    s = (t - t1) / T
    r = 1.0 - s
    D = s ** 5 + r ** 5
    pos = Lr * s ** 5 / D
    vel = (Lr / T) * 5.0 * s ** 4 * r ** 4 / D ** 2
    acc = (Lr / T ** 2) * 10.0 * s ** 3 * r ** 3 * (
        2.0 * (1.0 - 2.0 * s) * D - 5.0 * s * r * (s ** 4 - r ** 4)) / D ** 3
    return pos, vel, acc


def ramped_phase(t: float, omega: float, ramp: float) -> tuple[float, float, float]:
    """(theta [rad], theta', theta'') of a phase whose rate rises from 0 to omega [rad/s]
    over `ramp` [s] as a smoothstep (3 s^2 - 2 s^3), so a curve starts at rest with a
    continuous acceleration: theta = omega ramp (s^3 - s^4 / 2) for s = t / ramp < 1."""
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    if ramp <= 0.0 or t >= ramp:
        t0 = 0.5 * ramp if ramp > 0 else 0.0
        return omega * (t - t0), omega, 0.0
    s = t / ramp
    return omega * ramp * (s ** 3 - 0.5 * s ** 4), omega * (3 * s * s - 2 * s ** 3), omega * (6 * s - 6 * s * s) / ramp


def curve_reference(t: float, phase, p, dp, ddp, height, yaw_factor: float) -> Reference:
    """Reference of a curve p(theta) [m] (with dp/dtheta, d2p/dtheta2, shape (3,) each)
    at phase (theta, theta', theta''), lifted by the eq. (36) step `height` (pos, vel,
    acc on z), yaw = yaw_factor theta (chain rule: v = p' theta', a = p' theta'' +
    p'' theta'^2)."""
    th, w, dw = phase
    pos, vel, acc = np.array(p), dp * w, dp * dw + ddp * (w * w)
    pos[2] += height[0]
    vel[2] += height[1]
    acc[2] += height[2]
    return Reference(t, pos, vel, acc, yaw_factor * th, yaw_factor * w, yaw_factor * dw)


def laps_period(period: float) -> float:
    """Angular rate [rad/s] of one lap in `period` [s]."""
    return 2.0 * math.pi / period
