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
"""The second plant: RotorPy's Multirotor (rotorpy on PyPI), stepped as rotorpy.simulate steps it.

RotorPy integrates its own body: quaternion attitude, first-order motor lag (its tau_m),
rotor drag and induced inflow (k_d, k_z), parasitic drag (c_D), its allocation of a
collective thrust and body moments to rotor speeds, and scipy's adaptive RK45 over each
period. It flies a vehicle of RotorPy's own parameter files (core.vehicles
"rotorpy:<name>"), with the flying mass and inertia of the Vehicle (a payload, a drawn
inertia), and the rest of its data from the file.

The command (u1 [N], u2, u3, u4 [N m]) is RotorPy's cmd_ctbm (collective thrust and body
moments), held over the period. Scenarios map onto it (README "Two plants"):
- payload: the flying mass;
- air velocities (`air_wind`, `turbulence`): RotorPy's wind, acting through its drag;
- eq. 38's gust, an acceleration in the paper, becomes the air velocity whose drag at
  hover gives the vehicle that acceleration: w = m a / D, D per axis the linear drag of
  the four rotors at hover speed (4 k_d Omega_h horizontally, 4 k_z Omega_h vertically);
- noise and delay act on the odometry (rmfc_ros.plant.simulator), as on the paper plant.
As rotorpy.simulate does, the air velocity of a step is sampled at the step's end (its
new time) at the position it starts from, and held over it.

The state is the paper plant's layout, shape (16,): position [m], world velocity [m/s],
ZYX Euler angles [rad] (yaw unwrapped, continuous), body rates [rad/s], rotor speeds
[rad/s].
"""
from __future__ import annotations

import copy
import importlib
import math

import numpy as np

from rmfc_ros.core.rotations import body_rates_to_euler_rates, euler_to_quaternion, quaternion_to_euler
from rmfc_ros.core.validation import ConfigError, require_positive
from rmfc_ros.core.vehicles import Vehicle


def _rotorpy():
    """RotorPy's Multirotor class, or a ConfigError naming the extra it needs."""
    try:
        # deferred: rotorpy is the experiments extra's, and only this plant needs it
        return importlib.import_module("rotorpy.vehicles.multirotor").Multirotor
    except ImportError:
        raise ConfigError("plant rotorpy needs the rotorpy package: pip install 'rmfc_ros[experiments]' "
                          "(or pip install rotorpy)") from None


def hover_drag(params: dict, mass: float) -> np.ndarray:
    """D (3,) [N s/m]: the world-axis drag force per m/s of air velocity on the body at
    hover (rotor speeds holding `mass`, level, at rest), RotorPy's rotor drag linearised."""
    omega = math.sqrt(mass * 9.81 / (params["num_rotors"] * params["k_eta"]))
    n = params["num_rotors"]
    return np.array([n * params.get("k_d", 0.0) * omega] * 2 + [n * params.get("k_z", 0.0) * omega])


class ScenarioWind:
    """A RotorPy wind profile (update(t, position) -> air velocity (3,) [m/s] in the world)
    from a scenario's effects: the sum of its air velocities, plus its accelerations as the
    air velocity whose hover drag gives them (module docstring)."""

    def __init__(self, air=None, accel=None, mass: float = 1.0, drag=np.ones(3)):
        self.air, self.accel = air, accel
        self.scale = np.zeros(3)
        if accel is not None:
            drag = np.asarray(drag, float)
            if np.any(drag <= 0.0):
                raise ConfigError("this vehicle has no rotor drag (k_d, k_z) to carry an acceleration gust as wind")
            self.scale = mass / drag

    def update(self, t: float, position=None) -> np.ndarray:
        w = np.zeros(3)
        if self.air is not None:
            w += self.air(t)
        if self.accel is not None:
            w += self.scale * np.asarray(self.accel(t), float)
        return w


class RotorpyQuadrotor:
    """RotorPy's Multirotor with the paper plant's interface (rmfc_ros.plant.paper.Quadrotor):
    state (16,), reset(), step(cmd, t, dt), generalized_acceleration(cmd, t), energy().

    params: a Vehicle with `rotorpy` set; mass: the flying mass [kg]; accel, air: callables
    t -> (3,) as for Quadrotor (module docstring: how they act); drag: refused (RotorPy
    has its own)."""

    def __init__(self, params: Vehicle, mass: float | None = None, accel=None, air=None, drag=None):
        if not params.rotorpy:
            raise ConfigError(f"plant rotorpy flies RotorPy's vehicles (rotorpy:crazyflie, rotorpy:hummingbird); "
                              f"vehicle {params.name!r} is not one of them")
        if drag is not None:
            raise ConfigError("plant rotorpy has its own drag model: a drag override is refused")
        Multirotor = _rotorpy()
        self.p = params
        self.mass = require_positive("plant mass", params.m if mass is None else mass)
        self.quad_params = quad_params(params, self.mass)
        self.body = Multirotor(self.quad_params, control_abstraction="cmd_ctbm", aero=True, enable_ground=False)
        self.wind = ScenarioWind(air, accel, self.mass, hover_drag(self.quad_params, self.mass))
        self.reset()

    def reset(self, position=(0.0, 0.0, 0.0), eta=(0.0, 0.0, 0.0)) -> None:
        """At rest at the given pose, rotors at the speed that holds the flying mass."""
        hover = math.sqrt(self.mass * 9.81 / (4.0 * self.quad_params["k_eta"]))
        self.rp = {"x": np.array(position, float), "v": np.zeros(3), "q": np.array(euler_to_quaternion(eta)),
                   "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, hover)}
        self._psi = float(eta[2])
        self._sync()

    def _sync(self) -> None:
        s = self.rp
        eta = quaternion_to_euler(*s["q"].tolist())
        # RotorPy's attitude is a quaternion; the paper plant's yaw winds on past pi
        eta[2] = self._psi + math.remainder(eta[2] - self._psi, 2.0 * math.pi)
        self._psi = float(eta[2])
        self.state = np.concatenate((s["x"], s["v"], eta, s["w"], s["rotor_speeds"]))

    @staticmethod
    def control(cmd) -> dict:
        """RotorPy's cmd_ctbm control dict of a wrench (u1 [N], u2, u3, u4 [N m])."""
        cmd = np.asarray(cmd, float)
        return {"cmd_thrust": float(cmd[0]), "cmd_moment": cmd[1:4].copy()}

    def step(self, cmd, t: float, dt: float) -> None:
        """Hold cmd over [t, t + dt]: RotorPy's step, with the wind at t + dt (as simulate)."""
        self.rp["wind"] = self.wind.update(t + dt, self.rp["x"])
        self.rp = self.body.step(self.rp, self.control(cmd), dt)
        self._sync()

    def generalized_acceleration(self, cmd, t: float) -> np.ndarray:
        """True q'' (6,) [m/s^2, rad/s^2] at time t under cmd, from RotorPy's own state
        derivative at the wind of time t; eta'' by a directional difference of the Euler
        kinematics (as Quadrotor's)."""
        s = dict(self.rp, wind=self.wind.update(t, self.rp["x"]))
        d = self.body.statedot(s, self.control(cmd), 0.0)
        x, eps = self.state, 1e-6
        eta_dot = body_rates_to_euler_rates(x[6:9], x[9:12])
        eta_dot2 = body_rates_to_euler_rates(x[6:9] + eps * eta_dot, x[9:12] + eps * d["wdot"])
        return np.concatenate((d["vdot"], (eta_dot2 - eta_dot) / eps))

    def energy(self) -> float:
        """Kinetic + potential energy [J] of the rigid body (rotors excluded)."""
        x, I = self.state, self.body.inertia   # noqa: E741
        w = x[9:12]
        return 0.5 * self.mass * float(x[3:6] @ x[3:6]) + 0.5 * float(w @ I @ w) + self.mass * 9.81 * x[2]


def quad_params(vehicle: Vehicle, mass: float) -> dict:
    """RotorPy's quad_params of the vehicle's file, with the Vehicle's flying mass and
    principal inertias (a payload, a drawn inertia)."""
    module = importlib.import_module(f"rotorpy.vehicles.{vehicle.rotorpy}_params")   # deferred: as _rotorpy
    p = copy.deepcopy(module.quad_params)
    p.update(mass=float(mass), Ixx=vehicle.Ix, Iyy=vehicle.Iy, Izz=vehicle.Iz)
    return p
