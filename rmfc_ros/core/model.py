"""The paper's nominal quadrotor model, eq. (1)-(3) and its compact form eq. (6).

    M q'' + C(q, q') q' + G = B u,        q = (x, y, z, phi, theta, psi)
    q'' = F(q, q') + Bc u,  F = -M^-1 (C q' + G),  Bc = M^-1 B,  B = I6

u = (Ux, Uy, Uz, u2, u3, u4): the thrust vector in the world, u1 R(eta) e3 [N], and the body
torques [N m]. Units: SI throughout, angles in rad. This is the controller's model: the
simulated plant (sim_node.dynamics) is a different, richer body.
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
    (default: params). design_gain = its diag(Bc), (6,): what a model-free law's design
    constants are scaled by (MFC's alpha), which a wrong model must not move."""

    def __init__(self, params: ModelParams, design: ModelParams | None = None):
        self.params = params
        p = params
        self.mass_matrix = np.diag([p.m, p.m, p.m, p.Ix, p.Iy, p.Iz])
        self.input_gain = 1.0 / np.diag(self.mass_matrix)  # diag of Bc = M^-1, shape (6,)
        self.gravity = np.array([0.0, 0.0, p.m * p.g, 0.0, 0.0, 0.0])
        d = design or params
        self.design_gain = 1.0 / np.array([d.m, d.m, d.m, d.Ix, d.Iy, d.Iz])

    def coriolis(self, eta_dot) -> np.ndarray:
        """The attitude Coriolis/gyroscopic term 𝒞(eta') eta' of eq. (2) [N m], shape (3,).

        (Iz-Iy) theta' psi', (Ix-Iz) phi' psi', (Iy-Ix) phi' theta' -- the 1/2 of eq. (2)
        is right: each product appears twice in the matrix-vector product.
        """
        p = self.params
        dphi, dtheta, dpsi = eta_dot
        return np.array([(p.Iz - p.Iy) * dtheta * dpsi,
                         (p.Ix - p.Iz) * dphi * dpsi,
                         (p.Iy - p.Ix) * dphi * dtheta])

    def drift(self, q_dot) -> np.ndarray:
        """F(q, q') = -M^-1 (C q' + G) of eq. (6) [m/s^2, rad/s^2], shape (6,)."""
        c = self.coriolis(q_dot[3:6])
        p = self.params
        return np.array([0.0, 0.0, -p.g, -c[0] / p.Ix, -c[1] / p.Iy, -c[2] / p.Iz])

    def hover_input(self) -> np.ndarray:
        """The input u of eq. (6) that holds the vehicle still: (0, 0, m g, 0, 0, 0)."""
        return self.gravity.copy()


def thrust_vector_to_attitude(U, psi_r: float = 0.0, max_tilt: float = math.radians(60)):
    """Eq. (4)-(5): thrust vector U [N] in the world -> (u1 [N], phi_r, theta_r [rad]).

    u1 = |U|, ux = Ux/u1, uy = Uy/u1,
    phi_r = asin(ux sin psi_r - uy cos psi_r),
    theta_r = asin((ux cos psi_r + uy sin psi_r) / cos phi_r).
    The asin arguments are clipped to sin(max_tilt) so a large horizontal demand gives
    the largest allowed tilt instead of a NaN. U with Uz <= 0 asks for a force rotors
    cannot give (they only push along +z body, and eq. 5 is defined for Uz > 0): u1 is 0
    there, the tilt still follows U's direction, clipped. |U| with the sign dropped made a
    vehicle asked to fall faster than g climb, harder the larger the error.
    """
    u1 = math.sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2])
    if u1 < 1e-9:
        return 0.0, 0.0, 0.0
    ux, uy = U[0] / u1, U[1] / u1
    lim = math.sin(max_tilt)
    s, c = math.sin(psi_r), math.cos(psi_r)
    phi = math.asin(max(-lim, min(lim, ux * s - uy * c)))
    theta = math.asin(max(-lim, min(lim, (ux * c + uy * s) / math.cos(phi))))
    return (u1 if U[2] > 0.0 else 0.0), phi, theta


def generalized_input(cmd, axis) -> np.ndarray:
    """The input u of eq. (6), shape (6,), for a wrench cmd = (u1, u2, u3, u4) whose thrust
    acts along the world unit vector `axis` (R(eta) e3): (u1 axis, u2, u3, u4)."""
    u1 = cmd[0]
    return np.array([u1 * axis[0], u1 * axis[1], u1 * axis[2], cmd[1], cmd[2], cmd[3]])
