"""The paper's 3D square reference, eq. (36), with closed-form derivatives (READING.md).

One smooth step of height Lr [m] and duration T [s], s = (t - t1)/T in (0, 1]:
    sigma  = Lr s^5 / D,                D = s^5 + (1-s)^5
    sigma' = (Lr/T) 5 s^4 (1-s)^4 / D^2
    sigma''= (Lr/T^2) 10 s^3 (1-s)^3 [2(1-2s) D - 5 s(1-s)(s^4 - (1-s)^4)] / D^3
The square holds the step up at t1 and down at t3 on each axis. Peak speed 2 m/s, peak
acceleration 3.05 m/s^2 for the paper's T = 5 s, Lr = 2 m.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rmfc_ros.core.validation import ConfigError, require_positive


def smooth_step(t: float, t1: float, T: float, Lr: float) -> tuple[float, float, float]:
    """(sigma, sigma', sigma'') of a rising step that starts at t1 [s]; units m, m/s, m/s^2."""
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


@dataclass(frozen=True)
class Reference:
    """One reference sample: position [m], velocity [m/s], acceleration [m/s^2] in the
    world (ENU), each shape (3,), and yaw psi_r [rad] with its rate and acceleration."""

    t: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    yaw: float = 0.0
    yaw_rate: float = 0.0
    yaw_acceleration: float = 0.0


@dataclass(frozen=True)
class SquareTrajectory:
    """Eq. (36) on x, y and z: sigma up at t1 and down at t3 per axis; yaw 0."""

    T: float = 5.0
    Lr: float = 2.0
    t1: tuple = (5.0, 10.0, 0.0)
    t3: tuple = (25.0, 30.0, 35.0)
    duration: float = 40.0
    offset: tuple = field(default=(0.0, 0.0, 0.0))

    def __post_init__(self):
        require_positive("trajectory.T", self.T)
        require_positive("trajectory.duration", self.duration)
        for a in range(3):
            if self.t3[a] < self.t1[a] + self.T:
                raise ConfigError(f"trajectory: axis {a} steps down (t3={self.t3[a]}) before "
                                  f"it has risen (t1+T={self.t1[a] + self.T})")

    def sample(self, t: float) -> Reference:
        """The reference at time t [s]."""
        pos, vel, acc = np.zeros(3), np.zeros(3), np.zeros(3)
        for a in range(3):
            up = smooth_step(t, self.t1[a], self.T, self.Lr)
            down = smooth_step(t, self.t3[a], self.T, self.Lr)
            pos[a] = self.offset[a] + up[0] - down[0]
            vel[a] = up[1] - down[1]
            acc[a] = up[2] - down[2]
        return Reference(t, pos, vel, acc)

    @classmethod
    def from_dict(cls, d: dict | None) -> "SquareTrajectory":
        d = dict(d or {})
        for k in ("t1", "t3", "offset"):
            if k in d:
                d[k] = tuple(float(v) for v in d[k])
        try:
            return cls(**d)
        except TypeError as e:
            raise ConfigError(f"trajectory: {e}") from None
