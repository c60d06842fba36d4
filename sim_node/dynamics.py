"""The "true" quadrotor the simulator integrates (READING.md "Plant beyond the nominal model").

It is deliberately richer than the controller's nominal model (rmfc_ros.core.model):
- full rigid-body rotation: body rates omega = (p, q, r) with Euler's equations
  I omega' = tau - omega x I omega - Kfa omega + gyro, and ZYX Euler kinematics
  eta' = W(eta)^-1 omega (the nominal model uses eta'' directly);
- translational aerodynamic friction m v' = T R e3 - m g e3 - Kft v (+ m a_wind);
- "+"-configuration rotor mixing (AR.Drone constants), rotor-speed saturation, optional
  first-order motor lag and rotor gyroscopic torque.
Friction is linear in the velocity (a choice; README "Choices").
State x, shape (16,): position [m] (3), world velocity [m/s] (3), Euler angles [rad] (3),
body rates [rad/s] (3), rotor speeds [rad/s] (4). The command (u1 [N], u2, u3, u4 [N m])
is held over each control period (ZOH) and integrated with RK4 substeps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.rotations import body_rates_to_euler_rates
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive, require_vector


@dataclass(frozen=True)
class PlantParams:
    """Physical parameters of the simulated vehicle, SI units (defaults: Table 1, AR.Drone)."""

    m: float = 0.429
    Ix: float = 0.0022
    Iy: float = 0.0029
    Iz: float = 0.0048
    g: float = 9.81
    Kft: tuple = (5.567e-4, 5.567e-4, 6.354e-4)   # translational friction [N s/m]
    Kfa: tuple = (5.567e-4, 5.567e-4, 6.354e-4)   # rotational friction [N m s/rad]
    thrust_coeff: float = 8.048e-6                 # b [N s^2]
    drag_coeff: float = 2.423e-7                   # d [N m s^2]
    arm: float = 0.1785                            # l [m]
    rotor_inertia: float = 2.03e-5                 # Jr [kg m^2]
    gyroscopic: bool = True
    max_speed_factor: float = 2.0                  # rotor speed limit / hover speed (m g)
    motor_time_constant: float = 0.0               # [s]; 0 = rotors follow at once
    substeps: int = 2                              # RK4 steps per control period

    def __post_init__(self):
        for k in ("m", "Ix", "Iy", "Iz", "g", "thrust_coeff", "drag_coeff", "arm",
                  "max_speed_factor"):
            require_positive(f"plant.{k}", getattr(self, k))
        for k in ("rotor_inertia", "motor_time_constant"):
            require_nonnegative(f"plant.{k}", getattr(self, k))
        object.__setattr__(self, "Kft", tuple(require_vector("plant.Kft", self.Kft, 3, require_nonnegative)))
        object.__setattr__(self, "Kfa", tuple(require_vector("plant.Kfa", self.Kfa, 3, require_nonnegative)))
        if not isinstance(self.substeps, int) or self.substeps < 1:
            raise ConfigError(f"plant.substeps must be an integer >= 1, got {self.substeps!r}")

    @property
    def hover_speed(self) -> float:
        """Rotor speed [rad/s] that holds the nominal (unloaded) mass m in hover."""
        return math.sqrt(self.m * self.g / (4.0 * self.thrust_coeff))

    @classmethod
    def from_dict(cls, d: dict | None) -> "PlantParams":
        try:
            return cls(**(d or {}))
        except TypeError as e:
            raise ConfigError(f"plant: {e}") from None


class Quadrotor:
    """The simulated rigid body. step(cmd, t, dt) advances the state by one control period.

    mass: the flying mass [kg] (payload scenarios carry more than params.m, with the same
    inertia: a point mass at the centre of mass). wind: callable t -> world acceleration
    [m/s^2], shape (3,), or None.
    """

    def __init__(self, params: PlantParams = PlantParams(), mass: float | None = None, wind=None):
        self.p = params
        self.mass = require_positive("plant mass", params.m if mass is None else mass)
        self.wind = wind
        b, d, l = params.thrust_coeff, params.drag_coeff, params.arm
        # wrench = A @ Omega^2 ("+" frame: rotors 1, 3 on the x axis, 2, 4 on the y axis)
        self._mix = np.array([[b, b, b, b],
                              [0.0, -l * b, 0.0, l * b],
                              [-l * b, 0.0, l * b, 0.0],
                              [-d, d, -d, d]])
        self._unmix = np.linalg.inv(self._mix)
        self.max_speed = params.max_speed_factor * params.hover_speed
        self.state = np.zeros(16)
        self.state[12:] = math.sqrt(self.mass * params.g / (4.0 * b))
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
            self._rates = (key, rotor_cmd, self.derivative(self.state, t, rotor_cmd))
        return self._rates[1], self._rates[2]

    def derivative(self, x: np.ndarray, t: float, rotor_cmd: np.ndarray) -> np.ndarray:
        """dx/dt, shape (16,), at time t [s] with rotor speed commands (4,) [rad/s]."""
        p = self.p
        vx, vy, vz, phi, theta, psi, wp, wq, wr = x[3:12].tolist()
        lag = p.motor_time_constant > 0.0
        rot = x[12:16] if lag else rotor_cmd
        w1, w2, w3, w4 = rot.tolist()
        b, l, d = p.thrust_coeff, p.arm, p.drag_coeff
        s1, s2, s3, s4 = w1 * w1, w2 * w2, w3 * w3, w4 * w4
        thrust = b * (s1 + s2 + s3 + s4)
        tx, ty, tz = l * b * (s4 - s2), l * b * (s3 - s1), d * (s2 + s4 - s1 - s3)
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        m = self.mass
        kx, ky, kz = p.Kft
        ax = thrust / m * (cp * st * cf + sp * sf) - kx / m * vx
        ay = thrust / m * (sp * st * cf - cp * sf) - ky / m * vy
        az = thrust / m * (ct * cf) - p.g - kz / m * vz
        if self.wind is not None:
            wx, wy, wz = self.wind(t)
            ax, ay, az = ax + wx, ay + wy, az + wz
        Ix, Iy, Iz = p.Ix, p.Iy, p.Iz
        fx, fy, fz = p.Kfa
        gx = gy = 0.0
        if p.gyroscopic:
            wrotor = -w1 + w2 - w3 + w4
            gx, gy = -p.rotor_inertia * wq * wrotor, p.rotor_inertia * wp * wrotor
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
        for i in range(n):
            ti = t + i * h
            if i:
                k1 = f(x, ti, rotor_cmd)
            k2 = f(x + 0.5 * h * k1, ti + 0.5 * h, rotor_cmd)
            k3 = f(x + 0.5 * h * k2, ti + 0.5 * h, rotor_cmd)
            k4 = f(x + h * k3, ti + h, rotor_cmd)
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
