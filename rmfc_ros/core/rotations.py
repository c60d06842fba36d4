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
"""ZYX (yaw-pitch-roll) Euler angles, rotation matrices and quaternions.

Conventions (the paper's, eq. 1-5; REP-103): world frame ENU with z up, body frame FLU.
eta = (phi, theta, psi) in rad are roll, pitch, yaw; R(eta) = Rz(psi) Ry(theta) Rx(phi)
maps body vectors into the world. Quaternions are (x, y, z, w), as in geometry_msgs.
Everything here is plain floats/numpy, shared by the plant and the controller so that the
wire conversions are the same on both sides.
"""
from __future__ import annotations

import math

import numpy as np


def rotation(eta) -> np.ndarray:
    """R(eta), (3, 3) body -> world, for ZYX Euler angles eta = (phi, theta, psi) [rad];
    (..., 3, 3) for eta (..., 3)."""
    eta = np.asarray(eta, float)
    if eta.ndim == 1:          # one vehicle: float math
        phi, theta, psi = eta.tolist()
        cf, sf = math.cos(phi), math.sin(phi)
        ct, st = math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        return np.array([
            [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf],
        ])
    cf, sf, ct, st, cp, sp = (f(eta[..., i]) for i, f in ((0, np.cos), (0, np.sin), (1, np.cos), (1, np.sin),
                                                          (2, np.cos), (2, np.sin)))
    return np.stack((np.stack((cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf), -1),
                     np.stack((sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf), -1),
                     np.stack((-st, ct * sf, ct * cf), -1)), -2)


def euler_of_rotation(R) -> np.ndarray:
    """ZYX Euler angles (..., 3) [rad] of rotation matrices (..., 3, 3); psi in [-pi, pi]."""
    R = np.asarray(R, float)
    return np.stack((np.arctan2(R[..., 2, 1], R[..., 2, 2]), -np.arcsin(np.clip(R[..., 2, 0], -1.0, 1.0)),
                     np.arctan2(R[..., 1, 0], R[..., 0, 0])), -1)


def thrust_direction(eta) -> np.ndarray:
    """R(eta) e3, (..., 3) for eta (..., 3): the world direction of the thrust (eq. 3's u
    column / u1)."""
    eta = np.asarray(eta, float)
    if eta.ndim == 1:          # one vehicle: float math
        phi, theta, psi = eta.tolist()
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        return np.array([cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf])
    phi, theta, psi = eta[..., 0], eta[..., 1], eta[..., 2]
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    return np.stack((cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf), -1)


def body_rates_to_euler_rates(eta, omega) -> np.ndarray:
    """Euler-angle rates deta/dt [rad/s] from body rates omega = (p, q, r) [rad/s], ZYX;
    (3,) or (..., 3) for a batch.

    Singular at theta = +-pi/2 (the paper excludes it, eq. 5).
    """
    eta, omega = np.asarray(eta, float), np.asarray(omega, float)
    if eta.ndim == 1:          # one vehicle: float math, 10x faster than numpy on scalars
        phi, theta, _ = eta.tolist()
        p, q, r = omega.tolist()
        cf, sf = math.cos(phi), math.sin(phi)
        ct, tt = math.cos(theta), math.tan(theta)
        return np.array([p + sf * tt * q + cf * tt * r, cf * q - sf * r, (sf * q + cf * r) / ct])
    phi, theta = eta[..., 0], eta[..., 1]
    p, q, r = omega[..., 0], omega[..., 1], omega[..., 2]
    cf, sf, ct, tt = np.cos(phi), np.sin(phi), np.cos(theta), np.tan(theta)
    return np.stack((p + sf * tt * q + cf * tt * r, cf * q - sf * r, (sf * q + cf * r) / ct), -1)


def euler_rates_to_body_rates(eta, eta_dot) -> np.ndarray:
    """Body rates (p, q, r) [rad/s] from ZYX Euler rates, the inverse of the map above;
    (..., 3) for a batch."""
    eta, eta_dot = np.asarray(eta, float), np.asarray(eta_dot, float)
    phi, theta = eta[..., 0], eta[..., 1]
    dphi, dtheta, dpsi = eta_dot[..., 0], eta_dot[..., 1], eta_dot[..., 2]
    cf, sf, ct, st = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta)
    return np.stack((dphi - st * dpsi, cf * dtheta + sf * ct * dpsi, -sf * dtheta + cf * ct * dpsi), -1)


def euler_to_quaternion(eta) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of R(eta) for ZYX Euler angles [rad]."""
    phi, theta, psi = eta
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def quaternion_to_euler(x: float, y: float, z: float, w: float) -> np.ndarray:
    """ZYX Euler angles (phi, theta, psi) [rad] of a quaternion (x, y, z, w).

    The quaternion is normalised first; a zero or non-finite quaternion raises ValueError.
    """
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n) or n < 1e-9:
        raise ValueError(f"invalid orientation quaternion ({x}, {y}, {z}, {w})")
    x, y, z, w = x / n, y / n, z / n, w / n
    phi = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    s = max(-1.0, min(1.0, 2 * (w * y - z * x)))
    theta = math.asin(s)
    psi = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([phi, theta, psi])
