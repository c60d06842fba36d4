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
"""The paper's nominal quadrotor model, eq. (1)-(3) and its compact form eq. (6).

    M q'' + C(q, q') q' + G = B u,        q = (x, y, z, phi, theta, psi)
    q'' = F(q, q') + Bc u,  F = -M^-1 (C q' + G),  Bc = M^-1 B,  B = I6

u = (Ux, Uy, Uz, u2, u3, u4): the thrust vector in the world, u1 R(eta) e3 [N], and the body
torques [N m]. Units: SI throughout, angles in rad. This is the controller's model: the
simulated plant (rmfc_ros.plant.paper) is a different, richer body.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.validation import require_positive

GRAVITY = 9.81  # m/s^2


@dataclass(frozen=True)
class ModelParams:
    """Mass [kg], principal inertias [kg m^2] and gravity [m/s^2] of the nominal model
    (a vehicle file's, rmfc_ros.core.vehicles, with a scenario's model errors)."""

    m: float
    Ix: float
    Iy: float
    Iz: float
    g: float = GRAVITY

    def __post_init__(self):
        for name in ("m", "Ix", "Iy", "Iz", "g"):
            require_positive(name, getattr(self, name))

    def scaled(self, mass: float = 1.0, inertia: float = 1.0) -> "ModelParams":
        """A copy with the mass and all inertias multiplied by the given factors."""
        return ModelParams(self.m * mass, self.Ix * inertia, self.Iy * inertia,
                           self.Iz * inertia, self.g)


class NominalModel:
    """M, C q', G, F and Bc of eq. (1), (2), (6) for given ModelParams.

    design: the vehicle's own nominal parameters, before a scenario's model errors
    (default: params). design_gain = its diag(Bc): what a model-free law's design
    constants are scaled by (MFC's alpha), which a wrong model must not move.
    stack(models) makes one model of N vehicles: every array then has a leading axis of
    N ((N, 6) instead of (6,)) and every method takes and returns arrays with it.
    """

    def __init__(self, params: ModelParams, design: ModelParams | None = None, actuators=None):
        self.params = params
        # (mixer (4, 4), its inverse, rotor speed limit^2 [rad^2/s^2], motor time constant
        # [s]) of the vehicle file, or None: what the rotors give, for a law that must know (INDI)
        self.actuators = actuators
        self._set(*(np.array([[getattr(p, k) for k in ("m", "Ix", "Iy", "Iz")]], float)[0]
                    for p in (params, design or params)), params.g)

    def _set(self, nominal: np.ndarray, design: np.ndarray, g: float) -> None:
        """nominal, design: (..., 4) of (m, Ix, Iy, Iz)."""
        m, I = nominal[..., :1], nominal[..., 1:]   # noqa: E741 (the paper's I)
        self.g = float(g)
        self.inertia = I                                              # (..., 3) [kg m^2]
        self.mass_diag = np.concatenate((np.repeat(m, 3, -1), I), -1)   # diag(M), (..., 6)
        self.input_gain = 1.0 / self.mass_diag                        # diag of Bc = M^-1
        dm, dI = design[..., :1], design[..., 1:]
        self.design_gain = 1.0 / np.concatenate((np.repeat(dm, 3, -1), dI), -1)
        self.gravity = np.zeros_like(self.mass_diag)
        self.gravity[..., 2] = m[..., 0] * g
        # one vehicle: its inertias as floats (coriolis and drift in float math, measured
        # 3x faster than the array path on (3,) arrays; the ROS nodes call them every step)
        self._I = tuple(float(v) for v in I) if I.ndim == 1 else None

    @classmethod
    def stack(cls, models: list["NominalModel"]) -> "NominalModel":
        """One model of len(models) vehicles (leading axis N), same gravity."""
        out = cls.__new__(cls)
        out.params = [m.params for m in models]
        out.actuators = None if any(m.actuators is None for m in models) else tuple(
            np.array([m.actuators[i] for m in models]) for i in range(4))
        out._set(np.array([np.concatenate((m.mass_diag[2:3], m.inertia)) for m in models]),
                 np.array([np.concatenate((1 / m.design_gain[2:3], 1 / m.design_gain[3:])) for m in models]),
                 models[0].g)
        return out

    def achievable(self, cmd) -> np.ndarray:
        """The wrench (..., 4) the rotors give for a command (..., 4): rotor speeds
        saturated in [0, limit] as the plant does; the command itself without actuators."""
        if self.actuators is None:
            return np.asarray(cmd, float)
        return self._mix(self._squares(cmd))

    def _mix(self, squares) -> np.ndarray:
        return np.einsum("...ij,...j->...i", self.actuators[0], squares)

    def _squares(self, cmd) -> np.ndarray:
        _, unmix, max2, _ = self.actuators
        return np.clip(np.einsum("...ij,...j->...i", unmix, cmd), 0.0, np.asarray(max2)[..., None])

    def rotor_speeds(self, cmd) -> np.ndarray:
        """Rotor speeds [rad/s] (..., 4) the plant commands for a wrench (..., 4): the
        mixer's inverse, squares saturated in [0, limit^2] (actuators only)."""
        return np.sqrt(self._squares(cmd))

    def wrench(self, speeds) -> np.ndarray:
        """(u1 [N], u2, u3, u4 [N m]) (..., 4) of rotor speeds [rad/s] (..., 4) (actuators only)."""
        return self._mix(np.square(speeds))

    def lag_gain(self, Ts: float):
        """1 - exp(-Ts / tau_m) ((...,) 1 where tau_m = 0): the step of a first-order rotor
        lag held at its command over Ts [s] (ZOH), as the plant's motors; actuators only."""
        tau = np.asarray(self.actuators[3], float)
        with np.errstate(divide="ignore"):
            return np.where(tau > 0.0, -np.expm1(-Ts / tau), 1.0)

    @property
    def mass_matrix(self) -> np.ndarray:
        """M of eq. (1), (6, 6) (one vehicle)."""
        return np.diag(self.mass_diag)

    def coriolis(self, eta_dot) -> np.ndarray:
        """The attitude Coriolis/gyroscopic term 𝒞(eta') eta' of eq. (2) [N m], (..., 3).

        (Iz-Iy) theta' psi', (Ix-Iz) phi' psi', (Iy-Ix) phi' theta' -- the 1/2 of eq. (2)
        is right: each product appears twice in the matrix-vector product.
        """
        eta_dot = np.asarray(eta_dot, float)
        if self._I is not None and eta_dot.ndim == 1:
            Ix, Iy, Iz = self._I
            dphi, dtheta, dpsi = eta_dot.tolist()
            return np.array([(Iz - Iy) * dtheta * dpsi, (Ix - Iz) * dphi * dpsi, (Iy - Ix) * dphi * dtheta])
        dphi, dtheta, dpsi = eta_dot[..., 0], eta_dot[..., 1], eta_dot[..., 2]
        I = self.inertia   # noqa: E741 (the paper's I)
        return np.stack(((I[..., 2] - I[..., 1]) * dtheta * dpsi,
                         (I[..., 0] - I[..., 2]) * dphi * dpsi,
                         (I[..., 1] - I[..., 0]) * dphi * dtheta), -1)

    def drift(self, q_dot) -> np.ndarray:
        """F(q, q') = -M^-1 (C q' + G) of eq. (6) [m/s^2, rad/s^2], (..., 6)."""
        q_dot = np.asarray(q_dot, float)
        c = self.coriolis(q_dot[..., 3:6])
        if self._I is not None and q_dot.ndim == 1:
            Ix, Iy, Iz = self._I
            return np.array([0.0, 0.0, -self.g, -c[0] / Ix, -c[1] / Iy, -c[2] / Iz])
        out = np.zeros(np.broadcast_shapes(q_dot.shape, self.mass_diag.shape))
        out[..., 2] = -self.g
        out[..., 3:] = -c / self.inertia
        return out

    def hover_input(self) -> np.ndarray:
        """The input u of eq. (6) that holds the vehicle still: (0, 0, m g, 0, 0, 0), (..., 6)."""
        return self.gravity.copy()


def thrust_vector_to_attitude(U, psi_r=0.0, max_tilt: float = math.radians(60)):
    """Eq. (4)-(5): thrust vector U [N] in the world, (..., 3) -> (u1 [N], phi_r, theta_r
    [rad]), each (...):

    u1 = |U|, ux = Ux/u1, uy = Uy/u1,
    phi_r = asin(ux sin psi_r - uy cos psi_r),
    theta_r = asin((ux cos psi_r + uy sin psi_r) / cos phi_r).
    The asin arguments are clipped to sin(max_tilt) so a large horizontal demand gives
    the largest allowed tilt instead of a NaN. U with Uz <= 0 asks for a force rotors
    cannot give (they only push along +z body, and eq. 5 is defined for Uz > 0): u1 is 0
    there, the tilt still follows U's direction, clipped. |U| with the sign dropped made a
    vehicle asked to fall faster than g climb, harder the larger the error. |U| < 1e-9:
    (0, 0, 0).
    """
    U = np.asarray(U, float)
    if U.ndim == 1:            # one vehicle: float math (the nodes' every step)
        Ux, Uy, Uz = U.tolist()
        u1 = math.sqrt(Ux * Ux + Uy * Uy + Uz * Uz)
        if u1 < 1e-9:
            return 0.0, 0.0, 0.0
        ux, uy = Ux / u1, Uy / u1
        lim = math.sin(max_tilt)
        s, c = math.sin(psi_r), math.cos(psi_r)
        phi = math.asin(max(-lim, min(lim, ux * s - uy * c)))
        theta = math.asin(max(-lim, min(lim, (ux * c + uy * s) / math.cos(phi))))
        return (u1 if Uz > 0.0 else 0.0), phi, theta
    Ux, Uy, Uz = U[..., 0], U[..., 1], U[..., 2]
    n = np.sqrt(Ux * Ux + Uy * Uy + Uz * Uz)
    tiny = n < 1e-9
    safe = np.where(tiny, 1.0, n)
    ux, uy = Ux / safe, Uy / safe
    lim = math.sin(max_tilt)
    s, c = np.sin(psi_r), np.cos(psi_r)
    phi = np.arcsin(np.clip(ux * s - uy * c, -lim, lim))
    theta = np.arcsin(np.clip((ux * c + uy * s) / np.cos(phi), -lim, lim))
    u1 = np.where((Uz > 0.0) & ~tiny, n, 0.0)
    return u1, np.where(tiny, 0.0, phi), np.where(tiny, 0.0, theta)


def generalized_input(cmd, axis) -> np.ndarray:
    """The input u of eq. (6), (..., 6), for a wrench cmd = (u1, u2, u3, u4), (..., 4),
    whose thrust acts along the world unit vector `axis` (R(eta) e3), (..., 3):
    (u1 axis, u2, u3, u4)."""
    cmd, axis = np.asarray(cmd, float), np.asarray(axis, float)
    return np.concatenate((cmd[..., :1] * axis, cmd[..., 1:4]), -1)
