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
import numpy as np
import pytest

from rmfc_ros.core.trajectories.base import smooth_step
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.core.validation import ConfigError


def test_derivatives_match_finite_differences():
    traj = SquareTrajectory()
    h = 1e-5
    for t in np.linspace(0.01, 39.99, 1601):
        r = traj.sample(t)
        rp, rm = traj.sample(t + h), traj.sample(t - h)
        np.testing.assert_allclose(r.velocity, (rp.position - rm.position) / (2 * h), atol=1e-6)
        np.testing.assert_allclose(r.acceleration, (rp.velocity - rm.velocity) / (2 * h), atol=1e-5)


@pytest.mark.parametrize("t_join", [0.0, 5.0])
def test_joins_are_c2(t_join):
    # value, velocity and acceleration are continuous where a step starts and ends
    for t in (t_join, t_join + 5.0):
        before, after = smooth_step(t - 1e-9, 0.0 + t_join, 5.0, 2.0), smooth_step(t + 1e-9, t_join, 5.0, 2.0)
        np.testing.assert_allclose(before, after, atol=1e-6)


def test_square_shape_and_peaks():
    traj = SquareTrajectory()
    t = np.arange(0, 40.0001, 0.001)
    samples = [traj.sample(x) for x in t]
    pos = np.array([s.position for s in samples])
    vel = np.array([s.velocity for s in samples])
    acc = np.array([s.acceleration for s in samples])
    np.testing.assert_allclose(traj.sample(20.0).position, [2, 2, 2])
    np.testing.assert_allclose(traj.sample(40.0).position, [0, 0, 0], atol=1e-12)
    assert abs(vel.max() - 2.0) < 1e-3           # docs/paper/READING.md: peak speed 2 m/s
    assert abs(np.abs(acc).max() - 3.05) < 0.01  # and peak acceleration 3.05 m/s^2
    assert pos.min() >= -1e-12 and pos.max() <= 2 + 1e-12


def test_bad_trajectory_refused():
    with pytest.raises(ConfigError, match="steps down"):
        SquareTrajectory(t1=(5.0, 10.0, 0.0), t3=(7.0, 30.0, 35.0))
    with pytest.raises(ConfigError):
        SquareTrajectory(T=float("nan"))


from rmfc_ros.core.trajectories import available_trajectories, load_trajectory  # noqa: E402
from rmfc_ros.core.trajectories.waypoints import WaypointsTrajectory  # noqa: E402

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`


@pytest.mark.parametrize("name", available_trajectories())
def test_every_trajectory_starts_at_rest_and_its_derivatives_are_consistent(name):
    traj = load_trajectory(name)
    r0 = traj.sample(0.0)
    assert np.allclose(r0.position, 0.0, atol=1e-9)
    assert np.allclose(r0.velocity, 0.0, atol=1e-9)
    assert traj.duration > 0
    h = 1e-5
    for t in np.linspace(0.3, traj.duration - 0.3, 23):
        a, b = traj.sample(t - h), traj.sample(t + h)
        r = traj.sample(t)
        np.testing.assert_allclose((b.position - a.position) / (2 * h), r.velocity, atol=1e-4)
        np.testing.assert_allclose((b.velocity - a.velocity) / (2 * h), r.acceleration, atol=1e-3)
        assert (b.yaw - a.yaw) / (2 * h) == pytest.approx(r.yaw_rate, abs=1e-4)


def test_circle_yaw_winds_past_pi():
    traj = load_trajectory("circle")
    assert traj.sample(traj.duration).yaw > 2 * np.pi


def test_minimum_snap_passes_its_points_and_is_smooth_up_to_snap_at_the_knots():
    traj = WaypointsTrajectory(points=((0, 0, 1), (1, 0, 1), (1, 2, 2)), speed=0.7)
    for i, p in enumerate(((0, 0, 0), (0, 0, 1), (1, 0, 1), (1, 2, 2))):
        np.testing.assert_allclose(traj.derivatives(traj._t0[i])[0, :3], p, atol=1e-9)
    for knot in traj._t0[1:-1]:
        left, right = traj.derivatives(knot - 1e-9, 4), traj.derivatives(knot + 1e-9, 4)
        np.testing.assert_allclose(left, right, atol=1e-5 * (1 + np.abs(left).max()))
    np.testing.assert_allclose(traj.derivatives(traj._t0[-1], 3)[1:], 0.0, atol=1e-9)


def test_a_bad_trajectory_file_is_one_line(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("time,x,y,z\n0,0,0,0\n")
    with pytest.raises(ConfigError, match="header"):
        load_trajectory(str(f))
    f.write_text("t,x,y,z\n0,0,0,0\n1,0,0,x\n")
    with pytest.raises(ConfigError, match="line 3"):
        load_trajectory(str(f))
    y = tmp_path / "t.yaml"
    y.write_text("kind: circle\nradious: 2\n")
    with pytest.raises(ConfigError, match="radious"):
        load_trajectory(str(y))
    with pytest.raises(ConfigError, match="unknown trajectory"):
        load_trajectory("spiral")
