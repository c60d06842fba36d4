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
"""The gates and the failsafe law of rmfc_ros.core.safety (numpy only)."""
import math

import numpy as np
import pytest

from rmfc_ros.core.odometry import odom_from_state
from rmfc_ros.core.rotations import body_rates_to_euler_rates
from rmfc_ros.core.safety import (
    ClockGate,
    FailsafeParams,
    JumpGate,
    Limits,
    OdomGate,
    StampGate,
    check_command,
    check_estimate,
    check_state,
    failsafe_command,
    landed,
    saturate_command,
)
from rmfc_ros.core.trajectories.base import Reference
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.plant.paper import Quadrotor
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.inputs import odom_input, reference_input

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

TS = 10_000_000   # 10 ms in ns


def test_stamp_gate_takes_the_next_sample_even_before_its_clock_and_refuses_the_rest():
    g = StampGate(TS)
    assert g.check(0, now_ns=0) is None
    g.accept(0)
    assert g.check(TS, now_ns=0) is None                  # the clock message still in flight
    assert g.check(0, now_ns=0) == "stamp not newer than the last accepted"
    assert g.check(1000 * 10 ** 9, now_ns=0) == "stamp ahead of the clock"
    assert g.check(2 * TS, now_ns=0) == "stamp ahead of the clock"
    g.accept(TS)
    # a refused future stamp did not move the gate: the real stream goes on
    assert g.check(2 * TS, now_ns=TS) is None


def test_jump_gate_refuses_a_teleport_and_widens_with_the_gap():
    lim = Limits()
    g = JumpGate(lim)
    q, qd = np.zeros(6), np.array([1.0, 0, 0, 0, 0, 0])
    g.accept(q, qd, 0)
    assert g.check(np.array([0.01, 0, 0, 0, 0, 0]), TS) is None          # 1 m/s for 10 ms
    assert g.check(np.array([0.01, 0.5, 0, 0, 0, 0]), TS) == "position jump"  # spoofed +0.5 m
    # after 1 s without a sample the tolerance is 0.25 + 25 m: a real manoeuvre is taken
    assert g.check(np.array([1.0, 5.0, 0, 0, 0, 0]), 100 * TS) is None


def test_odom_gate_checks_bounds_before_the_jump():
    g = OdomGate(TS, Limits())
    assert g.check(np.array([1e308, 0, 0, 0, 0, 0]), np.zeros(6), 0, 0) == "position out of bounds"
    assert g.check(np.zeros(6), np.array([0, 0, 0, 0, 0, math.nan]), 0, 0) == "non-finite state"
    assert g.check(np.zeros(6), np.array([40.0, 0, 0, 0, 0, 0]), 0, 0) == "speed out of bounds"
    assert g.check(np.array([0, 0, 0, 1.5, 0, 0]), np.zeros(6), 0, 0) == "attitude out of bounds"


def test_command_and_estimate_limits():
    lim = Limits()
    assert check_command(np.array([4.2, 0, 0, 0]), lim) is None
    assert check_command(np.array([1e308, 0, 0, 0]), lim) == "thrust out of bounds"
    assert check_command(np.array([-1.0, 0, 0, 0]), lim) == "thrust out of bounds"
    assert check_command(np.array([4.2, math.nan, 0, 0]), lim) == "non-finite command"
    assert check_command(np.array([4.2, 0, 9.0, 0]), lim) == "torque out of bounds"
    np.testing.assert_array_equal(saturate_command(np.array([99.0, -9, 9, 0.1]), lim), [60.0, -5, 5, 0.1])
    assert check_estimate(np.full(6, 1e308), lim) == "estimate out of bounds"
    assert check_state(np.zeros(6), np.zeros(6), lim) is None
    with pytest.raises(ConfigError, match="limits.jump"):
        Limits(jump=-1.0)


@pytest.mark.parametrize("v0, tilt", [((1.5, -1.0, 0.8), 0.3), ((0.0, 0.0, -3.0), 0.0), ((0.5, 0.5, 2.0), -0.4)])
def test_failsafe_brakes_levels_and_descends_the_true_plant(v0, tilt):
    """From a moving, tilted vehicle the failsafe law flown on the simulated plant brings
    the speed down, levels it and settles into the 0.5 m/s descent; nothing non-finite."""
    p = load_vehicle()
    plant = Quadrotor(p)
    plant.reset(position=(1.0, 2.0, 3.0), eta=(tilt, -tilt, 0.7))
    plant.state[3:6] = v0
    speeds = []
    for k in range(300):
        x = plant.state
        eta = x[6:9]
        q = np.concatenate((x[0:3], eta))
        q_dot = np.concatenate((x[3:6], body_rates_to_euler_rates(eta, x[9:12])))
        cmd = failsafe_command(q, q_dot, p.m, (p.Ix, p.Iy, p.Iz), p.g)
        assert np.isfinite(cmd).all() and cmd[0] >= 0
        plant.step(cmd, k * 0.01, 0.01)
        speeds.append(np.linalg.norm(plant.state[3:6]))
    assert max(speeds) <= max(2.0, np.linalg.norm(v0) + 0.1)      # never faster than it was
    x = plant.state
    assert abs(x[3]) < 0.05 and abs(x[4]) < 0.05                  # horizontal speed gone
    assert x[5] == pytest.approx(-FailsafeParams().descent_rate, abs=0.05)
    assert abs(x[6]) < 0.02 and abs(x[7]) < 0.02                  # level


@pytest.mark.parametrize("z0, vz0", [(0.0, 0.0), (0.02, -0.05), (0.1, -0.2), (1.0, -0.5)])
def test_the_failsafe_stops_at_the_ground_and_lands(z0, vz0):
    """A failsafe near t = 0 (the square starts on the ground, z = 0): its 0.5 m/s descent
    went through the ground (true z -0.139 m in every such run of a fault round, -0.9 m
    after 2 s here). The descent slows as the ground nears and stops at it: z never below
    -1 cm, landed. (The paper's plant has no ground contact: a vehicle still diving at the
    ground when the failsafe engages passes below it before the brake holds.)"""
    p = load_vehicle()
    plant = Quadrotor(p)
    plant.reset(position=(0.0, 0.0, z0), eta=(0.0, 0.0, 0.0))
    plant.state[5] = vz0
    zs = []
    for k in range(400):
        x = plant.state
        q = np.concatenate((x[0:3], x[6:9]))
        q_dot = np.concatenate((x[3:6], body_rates_to_euler_rates(x[6:9], x[9:12])))
        plant.step(failsafe_command(q, q_dot, p.m, (p.Ix, p.Iy, p.Iz), p.g), k * 0.01, 0.01)
        zs.append(plant.state[2])
    x = plant.state
    assert min(zs) > -0.01
    assert landed(x[0:3], x[3:6])


@pytest.mark.parametrize("scale, refused", [(1e6, True), (1e-3, True), (1.02, True), (1 + 1e-7, False)])
def test_a_scaled_quaternion_is_refused_before_anything_normalises_it(scale, refused):
    """A quaternion scaled 1e6 on a pose at the origin used to pass, silently normalised;
    float32 rounding (1e-7) passes. The same holds for a reference's yaw rotation."""
    lim = Limits()
    odom = M.odom_msg(odom_from_state(0.0, [0.0, 0.0, 0.0], [0.1, -0.05, 0.3], [0.0] * 3, [0.0] * 3), TS)
    o = odom.pose.pose.orientation
    o.x, o.y, o.z, o.w = o.x * scale, o.y * scale, o.z * scale, o.w * scale
    got = odom_input(odom, OdomGate(TS, lim), TS)
    assert (got == "quaternion not of unit norm") == refused, got
    z3 = np.zeros(3)
    ref = M.reference_msg(Reference(0.01, z3, z3, z3, 0.4, 0.0, 0.0), TS)
    r = ref.points[0].transforms[0].rotation
    r.z, r.w = r.z * scale, r.w * scale
    got = reference_input(ref, StampGate(TS), lim, TS)
    assert (got == "quaternion not of unit norm") == refused, got


def test_clock_gate_refuses_a_jump_and_follows_a_clock_that_moved_on():
    g = ClockGate(TS)
    for k in range(3):
        assert g.check(k * TS) is None
        g.accept(k * TS)
    assert g.check(2 * TS) == "not newer than the last tick"
    assert g.check(1000 * 10 ** 9) == "a jump ahead of the last tick"     # one forged tick: refused
    assert g.check(3 * TS) is None                                        # the real next one is taken
    g.accept(3 * TS)
    assert g.check(5 * TS) == "a jump ahead of the last tick"            # a lost tick, reliable: refused
    lossy = ClockGate(TS, ticks=10)                                       # best effort may lose some
    lossy.accept(3 * TS)
    assert lossy.check(5 * TS) is None and lossy.check(13 * TS) is None and lossy.check(13 * TS + 1) is not None
    # a clock that did move on: RESYNC ticks in a row one period apart
    moved = [g.check(500 * TS + k * TS) for k in range(ClockGate.RESYNC)]
    assert moved[:-1] == ["a jump ahead of the last tick"] * (ClockGate.RESYNC - 1) and moved[-1] is None
