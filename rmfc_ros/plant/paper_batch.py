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
"""N simulated vehicles stepped at once: the plant of rmfc_ros.plant.paper with a leading
vehicle axis, each vehicle with its own body (mass, inertia, rotors, friction) and
disturbances. State (N, 16) as Quadrotor's; one RK4 with the same substeps and the same
stage times (integer ns).

A second implementation of the plant's equations, kept because one vehicle is measured
faster in float math (Quadrotor: 0.19 s per 40 s flight) than as a batch of one here
(bench/batch.py prints both); test_batch.py holds the two equal to 1e-9 m, with and
without motor lag (a first-order lag of each rotor's speed towards its command, time
constant motor_time_constant; 0 = the rotors follow at once, as in the paper).
"""
from __future__ import annotations

import numpy as np

from rmfc_ros.core.timebase import substep_times
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import Vehicle


class BatchPlant:
    """vehicles: N Vehicle; masses (N,) flying masses [kg]; accel(t) -> (N, 3) [m/s^2]
    and air(t) -> (N, 3) [m/s] or None (the disturbances' batch forms).

    Stored as (16, N) (one contiguous row per state variable: measured 3x faster than
    (N, 16) columns); `state` is its (N, 16) view. Without motor lag the rotor speeds are
    constant over a step, so thrust, torques and the rotors' momentum are computed once a
    step; with it (any vehicle of the batch), once an RK4 stage from the state's speeds.
    """

    def __init__(self, vehicles: list[Vehicle], masses, accel=None, air=None):
        if len({v.substeps for v in vehicles}) != 1:
            raise ConfigError("one batch flies one number of RK4 substeps")
        self.n = len(vehicles)
        self.substeps = vehicles[0].substeps
        f = lambda k: np.array([getattr(v, k) for v in vehicles], float)   # noqa: E731
        self.mass = np.asarray(masses, float)
        self.I = np.stack((f("Ix"), f("Iy"), f("Iz")))                  # (3, N)  # noqa: E741
        self.g = vehicles[0].g
        self.Kft_m = f("Kft").T / self.mass                             # (3, N)
        self.Kfa = f("Kfa").T
        self.b = f("thrust_coeff")
        self.mix = np.array([v.mixer() for v in vehicles]).transpose(1, 2, 0)    # (4, 4, N)
        self.unmix = np.linalg.inv(np.array([v.mixer() for v in vehicles]))      # (N, 4, 4)
        self.spins = np.array([[r[2] for r in v.rotors] for v in vehicles]).T    # (4, N)
        self.Jr = f("rotor_inertia") * np.array([v.gyroscopic for v in vehicles], float)
        self.max_speed2 = (f("max_speed_factor") * np.array([v.hover_speed for v in vehicles])) ** 2
        tau = f("motor_time_constant")
        self.lag = tau > 0.0                                             # (N,)
        self.tau = np.where(self.lag, tau, 1.0)
        self.accel, self.air = accel, air
        self.x = np.zeros((16, self.n))
        self.x[12:] = np.sqrt(self.mass * self.g / (4.0 * self.b))

    @property
    def state(self) -> np.ndarray:
        """(N, 16), as Quadrotor.state per vehicle (a view)."""
        return self.x.T

    def rotor_command(self, cmd: np.ndarray) -> np.ndarray:
        """(4, N) rotor speeds [rad/s] for wrenches (N, 4), saturated."""
        sq = np.einsum("nij,nj->in", self.unmix, cmd)
        return np.sqrt(np.clip(sq, 0.0, self.max_speed2))

    def _rotor_terms(self, rot: np.ndarray) -> tuple:
        """(thrust / m (N,), torques (3, N), rotor momentum h (N,)) of rotor speeds (4, N),
        summed in Quadrotor.derivative's order."""
        s1, s2, s3, s4 = rot * rot
        thrust = self.b * (s1 + s2 + s3 + s4)
        A = self.mix
        tau = [A[i, 0] * s1 + A[i, 1] * s2 + A[i, 2] * s3 + A[i, 3] * s4 for i in (1, 2, 3)]
        sp = self.spins
        h = self.Jr * (sp[0] * rot[0] + sp[1] * rot[1] + sp[2] * rot[2] + sp[3] * rot[3])
        return thrust / self.mass, tau, h

    def derivative(self, x: np.ndarray, t: float, terms: tuple) -> np.ndarray:
        """dx/dt (16, N) at time t [s] for state x (16, N) and _rotor_terms."""
        tm, (tx, ty, tz), h = terms
        vx, vy, vz, phi, theta, psi, p, q, r = x[3:12]
        cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
        if self.air is None:
            rx, ry, rz = vx, vy, vz
        else:
            w = self.air(t)
            rx, ry, rz = vx - w[:, 0], vy - w[:, 1], vz - w[:, 2]
        k = self.Kft_m
        out = np.empty_like(x)
        out[0:3] = x[3:6]
        out[3] = tm * (cp * st * cf + sp * sf) - k[0] * rx
        out[4] = tm * (sp * st * cf - cp * sf) - k[1] * ry
        out[5] = tm * (ct * cf) - self.g - k[2] * rz
        if self.accel is not None:
            out[3:6] += self.accel(t).T
        I, f = self.I, self.Kfa  # noqa: E741 -- the inertia, as in the equations
        tt = st / ct
        out[6] = p + sf * tt * q + cf * tt * r
        out[7] = cf * q - sf * r
        out[8] = (sf * q + cf * r) / ct
        out[9] = (tx - (I[2] - I[1]) * q * r - f[0] * p - q * h) / I[0]
        out[10] = (ty - (I[0] - I[2]) * p * r - f[1] * q + p * h) / I[1]
        out[11] = (tz - (I[1] - I[0]) * p * q - f[2] * r) / I[2]
        out[12:] = 0.0
        return out

    def lagged(self, x: np.ndarray, t: float, rot: np.ndarray) -> np.ndarray:
        """dx/dt (16, N) with motor lag: a lagging vehicle's rotors turn at the state's
        speeds x[12:16] and tend to the command rot (4, N) with its time constant; the
        others' at rot."""
        speeds = np.where(self.lag, x[12:16], rot)
        out = self.derivative(x, t, self._rotor_terms(speeds))
        out[12:] = np.where(self.lag, (rot - x[12:16]) / self.tau, 0.0)
        return out

    def step(self, cmd: np.ndarray, t: float, dt: float) -> None:
        """Hold cmd (N, 4) over [t, t + dt]; RK4 substeps at Quadrotor's stage times."""
        rot = self.rotor_command(cmd)
        n = self.substeps
        h = dt / n
        x = self.x
        if self.lag.any():
            f, arg = self.lagged, rot
        else:
            f, arg = self.derivative, self._rotor_terms(rot)
        for t1, tm, t4 in substep_times(t, dt, n):
            k1 = f(x, t1, arg)
            k2 = f(x + 0.5 * h * k1, tm, arg)
            k3 = f(x + 0.5 * h * k2, tm, arg)
            k4 = f(x + h * k3, t4, arg)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        x[12:16] = np.where(self.lag, x[12:16], rot)
        self.x = x
