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
"""The "true" quadrotor the simulator integrates (docs/paper/READING.md "Plant beyond the nominal model").

It is deliberately richer than the controller's nominal model (rmfc_ros.core.model):
- full rigid-body rotation: body rates omega = (p, q, r) with Euler's equations
  I omega' = tau - omega x I omega - Kfa omega + gyro, and ZYX Euler kinematics
  eta' = W(eta)^-1 omega (the nominal model uses eta'' directly);
- translational aerodynamic friction m v' = T R e3 - m g e3 - Kft v (+ m a_wind);
- rotor mixing from the vehicle's arm geometry (rmfc_ros.core.vehicles), rotor-speed
  saturation, optional first-order motor lag and rotor gyroscopic torque
  -omega x h, h = Jr sum_i s_i Omega_i e3 (s_i = +1 for a rotor turning about +z).
Friction is linear in the air-relative velocity (a choice; README "Choices").
State x, shape (16,): position [m] (3), world velocity [m/s] (3), Euler angles [rad] (3),
body rates [rad/s] (3), rotor speeds [rad/s] (4). The command (u1 [N], u2, u3, u4 [N m])
is held over each control period (ZOH) and integrated with RK4 substeps.
"""
from __future__ import annotations

import math

import numpy as np

from rmfc_ros.core.rotations import body_rates_to_euler_rates
from rmfc_ros.core.timebase import just_after, substep_times
from rmfc_ros.core.validation import require_positive, require_vector
from rmfc_ros.core.vehicles import Vehicle, load_vehicle


class Quadrotor:
    """The simulated rigid body. step(cmd, t, dt) advances the state by one control period.

    mass: the flying mass [kg] (payload scenarios carry more than params.m, with the same
    inertia: a point mass at the centre of mass). accel: callable t -> world acceleration
    [m/s^2], shape (3,), or None (eq. 38's gust). air: callable t -> air velocity in the
    world [m/s], shape (3,), or None (still air); the friction acts on the velocity
    relative to the air, with coefficients `drag` [N s/m] (3,) (default: the vehicle's Kft).
    """

    def __init__(self, params: Vehicle | None = None, mass: float | None = None, accel=None,
                 air=None, drag=None):
        params = params or load_vehicle()
        self.p = params
        self.mass = require_positive("plant mass", params.m if mass is None else mass)
        self.accel = accel
        self.air = air
        self.drag = tuple(require_vector("drag", drag, 3)) if drag is not None else params.Kft
        self._mix = params.mixer()            # wrench = A @ Omega^2
        self._unmix = np.linalg.inv(self._mix)
        self._cols = [tuple(float(v) for v in row) for row in self._mix[1:]]   # torque rows
        self._spins = tuple(r[2] for r in params.rotors)
        self.max_speed = params.max_speed_factor * params.hover_speed
        self.state = np.zeros(16)
        self.state[12:] = math.sqrt(self.mass * params.g / (4.0 * params.thrust_coeff))
        self._rates = None   # ((t, cmd, state) bytes, rotor command, dx/dt): see rates_now

    def reset(self, position=(0.0, 0.0, 0.0), eta=(0.0, 0.0, 0.0)) -> None:
        """At rest at the given pose, rotors at the speed that holds the flying mass."""
        self.state[:] = 0.0
        self.state[0:3] = position
        self.state[6:9] = eta
        self.state[12:] = math.sqrt(self.mass * self.p.g / (4.0 * self.p.thrust_coeff))

    def rotor_command(self, cmd) -> np.ndarray:
        """Rotor speeds [rad/s], shape (4,), for a wrench (u1, u2, u3, u4), saturated."""
        sq = self._unmix @ np.asarray(cmd, dtype=float)
        return np.sqrt(np.clip(sq, 0.0, self.max_speed ** 2))

    def applied_wrench(self, rotor_speeds=None) -> np.ndarray:
        """(u1, u2, u3, u4) the rotors produce at the given (default: current) speeds."""
        w = self.state[12:] if rotor_speeds is None else rotor_speeds
        return self._mix @ (np.asarray(w) ** 2)

    def rates_now(self, cmd, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(rotor speed command (4,) [rad/s], dx/dt (16,)) at the current state under cmd
        at time t [s]. The plant node asks for the true disturbance at (state, t, cmd) and
        then steps from the same point, whose first RK4 stage is this very derivative: it
        is evaluated once (the key holds the state's bytes, so any change of it counts)."""
        cmd = np.asarray(cmd, dtype=float)
        key = (t, cmd.tobytes(), self.state.tobytes())
        if self._rates is None or self._rates[0] != key:
            rotor_cmd = self.rotor_command(cmd)
            self._rates = (key, rotor_cmd, self.derivative(self.state, just_after(t), rotor_cmd))
        return self._rates[1], self._rates[2]

    def derivative(self, x: np.ndarray, t: float, rotor_cmd: np.ndarray) -> np.ndarray:
        """dx/dt, shape (16,), at time t [s] with rotor speed commands (4,) [rad/s]."""
        p = self.p
        vx, vy, vz, phi, theta, psi, wp, wq, wr = x[3:12].tolist()
        lag = p.motor_time_constant > 0.0
        rot = x[12:16] if lag else rotor_cmd
        w1, w2, w3, w4 = rot.tolist()
        s1, s2, s3, s4 = w1 * w1, w2 * w2, w3 * w3, w4 * w4
        thrust = p.thrust_coeff * (s1 + s2 + s3 + s4)
        (a1, a2, a3, a4), (b1, b2, b3, b4), (c1, c2, c3, c4) = self._cols
        tx = a1 * s1 + a2 * s2 + a3 * s3 + a4 * s4
        ty = b1 * s1 + b2 * s2 + b3 * s3 + b4 * s4
        tz = c1 * s1 + c2 * s2 + c3 * s3 + c4 * s4
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        m = self.mass
        kx, ky, kz = self.drag
        rx, ry, rz = vx, vy, vz                 # velocity relative to the air
        if self.air is not None:
            wx, wy, wz = self.air(t)
            rx, ry, rz = vx - wx, vy - wy, vz - wz
        ax = thrust / m * (cp * st * cf + sp * sf) - kx / m * rx
        ay = thrust / m * (sp * st * cf - cp * sf) - ky / m * ry
        az = thrust / m * (ct * cf) - p.g - kz / m * rz
        if self.accel is not None:
            gx_, gy_, gz_ = self.accel(t)
            ax, ay, az = ax + gx_, ay + gy_, az + gz_
        Ix, Iy, Iz = p.Ix, p.Iy, p.Iz
        fx, fy, fz = p.Kfa
        gx = gy = 0.0
        if p.gyroscopic:
            # -omega x h with h = Jr sum_i s_i Omega_i e3: (-q h, p h, 0)
            s_1, s_2, s_3, s_4 = self._spins
            h = p.rotor_inertia * (s_1 * w1 + s_2 * w2 + s_3 * w3 + s_4 * w4)
            gx, gy = -wq * h, wp * h
        dp = (tx - (Iz - Iy) * wq * wr - fx * wp + gx) / Ix
        dq = (ty - (Ix - Iz) * wp * wr - fy * wq + gy) / Iy
        dr = (tz - (Iy - Ix) * wp * wq - fz * wr) / Iz
        tt = st / ct
        out = [vx, vy, vz, ax, ay, az,
               wp + sf * tt * wq + cf * tt * wr, cf * wq - sf * wr, (sf * wq + cf * wr) / ct,
               dp, dq, dr]
        if lag:
            tau_m = p.motor_time_constant
            out.extend(((rotor_cmd - x[12:16]) / tau_m).tolist())
        else:
            out.extend((0.0, 0.0, 0.0, 0.0))
        return np.array(out)

    def step(self, cmd, t: float, dt: float) -> None:
        """Hold cmd = (u1 [N], u2, u3, u4 [N m]) over [t, t + dt] (ZOH); RK4 substeps."""
        rotor_cmd, k1 = self.rates_now(cmd, t)
        n = self.p.substeps
        h = dt / n
        x = self.state
        f = self.derivative
        for i, (t1, tm, t4) in enumerate(substep_times(t, dt, n)):
            if i:
                k1 = f(x, t1, rotor_cmd)
            k2 = f(x + 0.5 * h * k1, tm, rotor_cmd)
            k3 = f(x + 0.5 * h * k2, tm, rotor_cmd)
            k4 = f(x + h * k3, t4, rotor_cmd)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if self.p.motor_time_constant == 0.0:
            x[12:16] = rotor_cmd
        self.state = x

    def generalized_acceleration(self, cmd, t: float) -> np.ndarray:
        """True q'' = (x'', y'', z'', phi'', theta'', psi'') [m/s^2, rad/s^2], shape (6,),
        at time t under cmd; eta'' by a directional difference of the Euler kinematics."""
        x = self.state
        _, dx = self.rates_now(cmd, t)
        eps = 1e-6
        eta_dot = body_rates_to_euler_rates(x[6:9], x[9:12])
        eta_dot2 = body_rates_to_euler_rates(x[6:9] + eps * dx[6:9], x[9:12] + eps * dx[9:12])
        return np.concatenate((dx[3:6], (eta_dot2 - eta_dot) / eps))

    def energy(self) -> float:
        """Kinetic + potential energy [J] of the rigid body (rotors excluded)."""
        x = self.state
        p = self.p
        rot = 0.5 * (p.Ix * x[9] ** 2 + p.Iy * x[10] ** 2 + p.Iz * x[11] ** 2)
        return 0.5 * self.mass * float(x[3:6] @ x[3:6]) + rot + self.mass * p.g * x[2]
