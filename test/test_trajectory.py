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
    assert abs(vel.max() - 2.0) < 1e-3           # READING.md: peak speed 2 m/s
    assert abs(np.abs(acc).max() - 3.05) < 0.01  # and peak acceleration 3.05 m/s^2
    assert pos.min() >= -1e-12 and pos.max() <= 2 + 1e-12


def test_bad_trajectory_refused():
    with pytest.raises(ConfigError, match="steps down"):
        SquareTrajectory(t1=(5.0, 10.0, 0.0), t3=(7.0, 30.0, 35.0))
    with pytest.raises(ConfigError):
        SquareTrajectory(T=float("nan"))
