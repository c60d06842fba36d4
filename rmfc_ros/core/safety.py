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
"""Input gates and the vehicle-side failsafe law (docs/architecture.md, "Faults"). Numpy only.

A node passes every message through a gate before the core sees it, and every output
through the same limits before it goes out, so no message on the network can put a
non-finite or implausible number into the loop. Gates name why they refuse (a short
reason, counted per reason by the node); they never raise for bad data.

Units: SI, angles in rad; stamps in integer ns of sim time (timebase.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from rmfc_ros.core.model import thrust_vector_to_attitude
from rmfc_ros.core.validation import ConfigError


@dataclass
class Limits:
    """Plausibility bounds of a quadrotor's state, commands and estimates.

    Generous by design: they reject what cannot be a flying vehicle (1e308, a teleport),
    never a hard manoeuvre. The jump gate is an innovation gate on position: a measured
    position may differ from the one predicted from the last accepted sample,
    p + v dt, by at most jump + max_acceleration dt^2 / 2 (the tolerance grows with the
    time since that sample, so a gap cannot lock the gate). Measured: the noise
    scenario's largest innovation is 0.03 m.
    """

    max_position: float = field(default=1000.0, metadata={"doc": "|p| from the odom origin [m]"})
    max_speed: float = field(default=30.0, metadata={"doc": "|v| [m/s]"})
    max_tilt: float = field(default=math.radians(80), metadata={"doc": "|roll|, |pitch| [rad]"})
    max_rate: float = field(default=20.0, metadata={"doc": "each Euler rate [rad/s]"})
    jump: float = field(default=0.25, metadata={"doc": "position innovation at dt = 0 [m]"})
    max_acceleration: float = field(default=50.0, metadata={"doc": "widens the jump gate with dt [m/s^2]"})
    max_thrust: float = field(default=60.0, metadata={"doc": "u1 [N]"})
    max_torque: float = field(default=5.0, metadata={"doc": "|u2|, |u3|, |u4| [N m]"})
    max_disturbance: float = field(default=500.0, metadata={"doc": "each generalized acceleration of dF^ "
                                                                   "[m/s^2, rad/s^2]"})
    quaternion_norm: float = field(default=0.01, metadata={"doc": "how far an orientation quaternion's norm "
                                                                  "may be from 1 [-]"})

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ConfigError(f"limits.{f.name} must be a finite number > 0, got {v!r}")


def check_state(q, q_dot, lim: Limits) -> str | None:
    """None if (q, q') [(6,), (6,): x y z phi theta psi and their rates] is plausible,
    else the reason."""
    if not (np.isfinite(q).all() and np.isfinite(q_dot).all()):
        return "non-finite state"
    if math.hypot(q[0], q[1], q[2]) > lim.max_position:
        return "position out of bounds"
    if math.hypot(q_dot[0], q_dot[1], q_dot[2]) > lim.max_speed:
        return "speed out of bounds"
    if abs(q[3]) > lim.max_tilt or abs(q[4]) > lim.max_tilt:
        return "attitude out of bounds"
    if max(abs(q_dot[3]), abs(q_dot[4]), abs(q_dot[5])) > lim.max_rate:
        return "rate out of bounds"
    return None


def check_quaternion(x: float, y: float, z: float, w: float, lim: Limits) -> str | None:
    """None if (x, y, z, w) is a unit quaternion to within lim.quaternion_norm. Checked
    before anything normalises it: a quaternion scaled 1e6 (or near zero) is a broken
    message, not a rotation (float32 sources are off 1 by about 1e-7)."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n):
        return "non-finite quaternion"
    if abs(n - 1.0) > lim.quaternion_norm:
        return "quaternion not of unit norm"
    return None


def check_command(cmd, lim: Limits) -> str | None:
    """None if cmd = (u1 [N], u2, u3, u4 [N m]) is finite and within the limits."""
    if not np.isfinite(cmd).all():
        return "non-finite command"
    if not 0.0 <= cmd[0] <= lim.max_thrust:
        return "thrust out of bounds"
    if max(abs(cmd[1]), abs(cmd[2]), abs(cmd[3])) > lim.max_torque:
        return "torque out of bounds"
    return None


def saturate_command(cmd, lim: Limits) -> np.ndarray:
    """cmd (4,) clipped to thrust in [0, max_thrust] and |torques| <= max_torque."""
    t = lim.max_torque
    return np.clip(cmd, [0.0, -t, -t, -t], [lim.max_thrust, t, t, t])


def check_estimate(a, lim: Limits) -> str | None:
    """None if a disturbance estimate, shape (6,), is finite and within the limit."""
    if not np.isfinite(a).all():
        return "non-finite estimate"
    if np.max(np.abs(a)) > lim.max_disturbance:
        return "estimate out of bounds"
    return None


def check_reference(position, lim: Limits) -> str | None:
    if not np.isfinite(position).all():
        return "non-finite reference"
    if math.hypot(*position) > lim.max_position:
        return "reference out of bounds"
    return None


class StampGate:
    """Stamps [ns] a stream may carry: newer than the last accepted one, and never ahead
    of the clock by more than one period.

    `now` is the receiver's clock (its /clock in sim time, or the wall clock); a stream
    may run one sample ahead of a clock message still in flight, so the reference is
    max(now, last accepted). The first stamp is judged against the clock alone.
    """

    def __init__(self, period_ns: int):
        self.period_ns = int(period_ns)
        self.last = None

    def check(self, ns: int, now_ns: int) -> str | None:
        if self.last is not None and ns <= self.last:
            return "stamp not newer than the last accepted"
        ref = now_ns if self.last is None else max(now_ns, self.last)
        if ns > ref + self.period_ns:
            return "stamp ahead of the clock"
        return None

    def accept(self, ns: int) -> None:
        self.last = ns


class ClockGate:
    """/clock ticks [ns] a node takes: newer than the last taken, and at most `ticks`
    periods past it (1 where every tick arrives, a reliable clock; a few more where a
    best-effort one may lose some). A tick further ahead is refused, never latched: one
    message at +1000 s cannot move a node's time. RESYNC refused ticks in a row, each one
    period after the one before, are a clock that did move on (a replay that skipped):
    the gate takes the last of them. The first tick is taken as it comes."""

    RESYNC = 3

    def __init__(self, period_ns: int, ticks: int = 1):
        self.period_ns, self.ticks = int(period_ns), int(ticks)
        self.last = None
        self._ahead = []        # the refused ticks in a row, one period apart

    def check(self, ns: int) -> str | None:
        if self.last is None:
            return None
        if ns <= self.last:
            return "not newer than the last tick"
        if ns <= self.last + self.ticks * self.period_ns:
            return None
        if not (self._ahead and ns == self._ahead[-1] + self.period_ns):
            self._ahead = []
        self._ahead.append(ns)
        if len(self._ahead) >= self.RESYNC:
            return None
        return "a jump ahead of the last tick"

    def accept(self, ns: int) -> None:
        self.last = ns
        self._ahead = []


class JumpGate:
    """Innovation gate on position (see Limits): check(q, q_dot, ns) against the last
    accepted sample; accept() after the other gates passed too."""

    def __init__(self, lim: Limits):
        self.lim = lim
        self.last = None     # (ns, position (3,), velocity (3,))

    def check(self, q, ns: int) -> str | None:
        if self.last is None:
            return None
        t0, p0, v0 = self.last
        dt = (ns - t0) * 1e-9
        predicted = p0 + v0 * dt
        tol = self.lim.jump + 0.5 * self.lim.max_acceleration * dt * dt
        err = q[:3] - predicted
        if math.sqrt(float(err @ err)) > tol:
            return "position jump"
        return None

    def accept(self, q, q_dot, ns: int) -> None:
        self.last = (ns, np.array(q[:3], float), np.array(q_dot[:3], float))


class OdomGate:
    """Every check an odometry sample passes, in order: stamp, plausibility, jump.
    check() returns the reason of the first failure; accept() records the sample."""

    def __init__(self, period_ns: int, lim: Limits):
        self.lim = lim
        self.stamps = StampGate(period_ns)
        self.jumps = JumpGate(lim)

    def check(self, q, q_dot, ns: int, now_ns: int) -> str | None:
        return (self.stamps.check(ns, now_ns) or check_state(q, q_dot, self.lim)
                or self.jumps.check(q, ns))

    def accept(self, q, q_dot, ns: int) -> None:
        self.stamps.accept(ns)
        self.jumps.accept(q, q_dot, ns)


@dataclass
class FailsafeParams:
    """The plant's failsafe (what a flight controller does when its offboard source is
    lost, like PX4's offboard-loss failsafe): level the vehicle, brake its horizontal
    speed, descend at `descent_rate` and slow to a stop at the ground. Gains are per unit
    mass/inertia."""

    descent_rate: float = 0.5     # [m/s]
    ground: float = 0.0           # z of the ground in the odom frame [m]: the flights start on it
    # height above the ground -> descent rate [1/s], at most descent_rate; with climb_gain 4
    # the approach is critically damped (no dip through the ground)
    land_gain: float = 1.0
    landed_height: float = 0.02   # [m] above the ground, at under landed_speed [m/s]: landed
    landed_speed: float = 0.1
    brake_gain: float = 2.0       # horizontal speed -> acceleration [1/s]
    climb_gain: float = 4.0       # vertical speed error -> acceleration [1/s]
    attitude_wn: float = 15.0     # attitude loop natural frequency [rad/s], damping 1
    max_tilt: float = math.radians(20)


def landed(q, q_dot, p: "FailsafeParams" = None) -> bool:
    """On the ground: within landed_height of it, slower than landed_speed."""
    p = p or FailsafeParams()
    return float(q[2]) - p.ground <= p.landed_height and float(np.linalg.norm(q_dot[:3])) <= p.landed_speed


def failsafe_command(q, q_dot, mass: float, inertia, g: float,
                     p: FailsafeParams = FailsafeParams()) -> np.ndarray:
    """The failsafe wrench (u1 [N], u2, u3, u4 [N m]) for the state (q, q') [(6,), (6,)].

    Outer loop: world acceleration a = (-kb vx, -kb vy, kc (-w - vz)), w = min(descent_rate,
    land_gain (z - ground)) (0 at and below the ground: it never descends through it); eq. 4-5
    turn m (a + g e3) into u1 and a roll/pitch reference of at most max_tilt; yaw is held
    (reference = the current yaw, zero rate). Inner loop: tau = I (wn^2 e - 2 wn e') per
    axis. inertia: (Ix, Iy, Iz) [kg m^2]."""
    v = q_dot[:3]
    # the vertical demand stays above -0.8 g so the thrust never has to point down
    descent = min(p.descent_rate, max(0.0, p.land_gain * (float(q[2]) - p.ground)))
    a = np.array([-p.brake_gain * v[0], -p.brake_gain * v[1],
                  max(-0.8 * g, p.climb_gain * (-descent - v[2]))])
    U = mass * (a + np.array([0.0, 0.0, g]))
    psi = float(q[5])
    u1, phi_r, theta_r = thrust_vector_to_attitude(U, psi, p.max_tilt)
    e = np.array([phi_r, theta_r, 0.0]) - np.array([q[3], q[4], 0.0])
    wn = p.attitude_wn
    tau = np.asarray(inertia, float) * (wn * wn * e - 2.0 * wn * np.asarray(q_dot[3:6], float))
    return np.array([u1, tau[0], tau[1], tau[2]])
