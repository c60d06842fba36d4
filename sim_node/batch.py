"""N simulated vehicles stepped at once: the plant of sim_node.dynamics with a leading
vehicle axis, each vehicle with its own body (mass, inertia, rotors, friction) and
disturbances. State (N, 16) as Quadrotor's; one RK4 with the same substeps and the same
stage times (integer ns).

A second implementation of the plant's equations, kept because one vehicle is measured
faster in float math (Quadrotor: 0.19 s per 40 s flight) than as a batch of one here
(bench/batch.py prints both); test_batch.py holds the two equal to 1e-9 m.
Motor lag is not batched (no vehicle file uses it): a vehicle with one is refused.
"""
from __future__ import annotations

import numpy as np

from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import Vehicle


class BatchPlant:
    """vehicles: N Vehicle; masses (N,) flying masses [kg]; accel(t) -> (N, 3) [m/s^2]
    and air(t) -> (N, 3) [m/s] or None (BatchDisturbances)."""

    def __init__(self, vehicles: list[Vehicle], masses, accel=None, air=None):
        if any(v.motor_time_constant > 0 for v in vehicles):
            raise ConfigError("the batched plant has no motor lag: motor_time_constant must be 0")
        if len({v.substeps for v in vehicles}) != 1:
            raise ConfigError("one batch flies one number of RK4 substeps")
        self.n = len(vehicles)
        self.substeps = vehicles[0].substeps
        f = lambda k: np.array([getattr(v, k) for v in vehicles], float)   # noqa: E731
        self.mass = np.asarray(masses, float)
        self.I = np.stack((f("Ix"), f("Iy"), f("Iz")), -1)             # (N, 3)
        self.g = vehicles[0].g
        self.Kft, self.Kfa = f("Kft"), f("Kfa")                         # (N, 3)
        self.b = f("thrust_coeff")
        self.mix = np.array([v.mixer() for v in vehicles])              # (N, 4, 4)
        self.unmix = np.linalg.inv(self.mix)
        self.spins = np.array([[r[2] for r in v.rotors] for v in vehicles])   # (N, 4)
        self.Jr = f("rotor_inertia") * np.array([v.gyroscopic for v in vehicles], float)
        self.max_speed2 = (f("max_speed_factor") * np.array([v.hover_speed for v in vehicles])) ** 2
        self.accel, self.air = accel, air
        self.state = np.zeros((self.n, 16))
        self.state[:, 12:] = np.sqrt(self.mass * self.g / (4.0 * self.b))[:, None]

    def rotor_command(self, cmd: np.ndarray) -> np.ndarray:
        """(N, 4) rotor speeds [rad/s] for wrenches (N, 4), saturated."""
        sq = np.einsum("nij,nj->ni", self.unmix, cmd)
        return np.sqrt(np.clip(sq, 0.0, self.max_speed2[:, None]))

    def derivative(self, x: np.ndarray, t: float, rot: np.ndarray) -> np.ndarray:
        """dx/dt (N, 16) at time t [s] with rotor speeds rot (N, 4) [rad/s]."""
        v, eta, w = x[:, 3:6], x[:, 6:9], x[:, 9:12]
        sq = rot * rot
        thrust = self.b * sq.sum(1)
        tau = np.einsum("nij,nj->ni", self.mix[:, 1:], sq)
        phi, theta, psi = eta[:, 0], eta[:, 1], eta[:, 2]
        cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
        rel = v if self.air is None else v - self.air(t)
        tm = thrust / self.mass
        out = np.empty_like(x)
        out[:, 0:3] = v
        out[:, 3] = tm * (cp * st * cf + sp * sf)
        out[:, 4] = tm * (sp * st * cf - cp * sf)
        out[:, 5] = tm * (ct * cf) - self.g
        out[:, 3:6] -= self.Kft / self.mass[:, None] * rel
        if self.accel is not None:
            out[:, 3:6] += self.accel(t)
        p, q, r = w[:, 0], w[:, 1], w[:, 2]
        h = self.Jr * (self.spins * rot).sum(1)
        I = self.I
        out[:, 9] = (tau[:, 0] - (I[:, 2] - I[:, 1]) * q * r - self.Kfa[:, 0] * p - q * h) / I[:, 0]
        out[:, 10] = (tau[:, 1] - (I[:, 0] - I[:, 2]) * p * r - self.Kfa[:, 1] * q + p * h) / I[:, 1]
        out[:, 11] = (tau[:, 2] - (I[:, 1] - I[:, 0]) * p * q - self.Kfa[:, 2] * r) / I[:, 2]
        tt = st / ct
        out[:, 6] = p + sf * tt * q + cf * tt * r
        out[:, 7] = cf * q - sf * r
        out[:, 8] = (sf * q + cf * r) / ct
        out[:, 12:] = 0.0
        return out

    def step(self, cmd: np.ndarray, t: float, dt: float) -> None:
        """Hold cmd (N, 4) over [t, t + dt]; RK4 substeps at Quadrotor's stage times."""
        rot = self.rotor_command(cmd)
        n = self.substeps
        h = dt / n
        t_ns, half_ns = round(t * 1e9), dt * 1e9 / (2 * n)
        at = lambda j: round(t_ns + j * half_ns) * 1e-9   # noqa: E731
        x, f = self.state, self.derivative
        for i in range(n):
            k1 = f(x, at(2 * i), rot)
            k2 = f(x + 0.5 * h * k1, at(2 * i + 1), rot)
            k3 = f(x + 0.5 * h * k2, at(2 * i + 1), rot)
            k4 = f(x + h * k3, at(2 * i + 2), rot)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        x[:, 12:16] = rot
        self.state = x
