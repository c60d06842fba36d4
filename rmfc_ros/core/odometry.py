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
"""What a nav_msgs/Odometry carries, as plain numbers, and its conversion to (q, q').

REP-103/105: pose of base_link in odom (ENU, z up), orientation as a quaternion (x, y, z, w),
twist in base_link (FLU): linear [m/s] and angular (body rates) [rad/s]. The plant writes
this, the nodes copy it field by field into and out of messages, and the controller side
converts it to the paper's generalized coordinates, so the headless and ROS runs see the
same floats.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.rotations import body_rates_to_euler_rates, euler_to_quaternion, quaternion_to_euler, rotation


@dataclass
class Odom:
    """Stamp t [s]; position (3,) [m]; orientation (4,) (x, y, z, w); linear, angular (3,)."""

    t: float
    position: np.ndarray
    orientation: np.ndarray
    linear: np.ndarray
    angular: np.ndarray


def odom_from_state(t: float, position, eta, v_world, omega) -> Odom:
    """Odometry of a body at `position` with ZYX angles eta, world velocity and body rates."""
    R = rotation(eta)
    return Odom(float(t), np.array(position, float), np.array(euler_to_quaternion(eta)),
                R.T @ np.asarray(v_world, float), np.array(omega, float))


def generalized_from_odom(odom: Odom) -> tuple[np.ndarray, np.ndarray]:
    """(q, q'), each (6,): (x, y, z, phi, theta, psi) and their rates (world velocity,
    Euler rates). Raises ValueError for a non-finite or degenerate message."""
    f = lambda v: np.asarray(v, dtype=float).tolist()   # noqa: E731
    return generalized_coordinates(f(odom.position), f(odom.orientation), f(odom.linear), f(odom.angular))


def generalized_coordinates(position: list, quat: list, linear: list, angular: list):
    """generalized_from_odom on plain float lists (3, 4, 3, 3) -- what the estimator and
    controller nodes call on each Odometry's fields, twice per control period."""
    if not all(map(math.isfinite, position + quat + linear + angular)):
        raise ValueError("odometry holds NaN or Inf")
    eta = quaternion_to_euler(*quat)
    v_world = rotation(eta) @ linear
    eta_dot = body_rates_to_euler_rates(eta, angular)
    return (np.array(position + eta.tolist()), np.concatenate((v_world, eta_dot)))
