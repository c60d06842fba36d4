"""The whole experiment without ROS: the same core pieces, called in the order the
lockstep nodes call them (DESIGN.md section 5), so a ROS run can reproduce it exactly.

Per step k (t_k = k Ts, k = 0..n): the plant measures (odom_k, truth_k); the trajectory
gives ref_k; the estimator takes odom_k and the input applied over the last period; the
controller turns (odom_k, ref_k, estimate_k) into cmd_k; the plant holds cmd_k to t_{k+1}.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core import metrics
from rmfc_ros.core.control.factory import ControlOptions, make_controller, make_estimator
from rmfc_ros.core.model import ModelParams, NominalModel
from rmfc_ros.core.odometry import generalized_from_odom
from rmfc_ros.core.scenario import Scenario
from rmfc_ros.core.timebase import step_time
from rmfc_ros.core.trajectories.square import SquareTrajectory
from sim_node.dynamics import PlantParams
from sim_node.simulator import Simulator


@dataclass
class RunLog:
    """Arrays of one run, n = number of samples: t (n,); q_true, q_meas (n, 6);
    q_ref (n, 6) (the position reference and the attitude reference the cascade
    commanded, filtered eta_r); cmd (n, 4);
    estimate, true_disturbance (n, 6)."""

    t: np.ndarray
    q_true: np.ndarray
    q_meas: np.ndarray
    q_ref: np.ndarray
    cmd: np.ndarray
    estimate: np.ndarray
    true_disturbance: np.ndarray

    def ise(self) -> float:
        return metrics.ise(self.t, self.q_true[:, :3], self.q_ref[:, :3])

    def isci(self) -> float:
        return metrics.isci(self.t, self.cmd[:, 0])

    def fitness(self) -> float:
        return metrics.fitness(self.t, self.q_true, self.q_ref)


class ControlSide:
    """Estimator + controller, fed as the controller node and estimator node are."""

    def __init__(self, scenario: Scenario, opts: ControlOptions, gains=None,
                 vehicle=None):
        self.model = NominalModel(scenario.controller_model(vehicle or ModelParams()))
        self.controller = make_controller(self.model, opts, gains)
        self.estimator = make_estimator(self.model, opts, self.controller)
        self._u_prev = None

    def step(self, odom, ref) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(cmd (4,), estimate (6,), measured q (6,)) for one odometry and reference."""
        q, q_dot = generalized_from_odom(odom)
        est = np.zeros(6)
        if self.estimator is not None:
            est = self.estimator.update(q, q_dot, self._u_prev)
        cmd = self.controller.compute(q, q_dot, ref, est)
        self._u_prev = cmd
        return cmd, est, q


def simulate(scenario: Scenario, opts: ControlOptions = ControlOptions(), gains=None,
             plant: PlantParams = PlantParams(), trajectory: SquareTrajectory = SquareTrajectory(),
             duration: float | None = None, stop_on_divergence: bool = True) -> RunLog:
    """Fly one run headless and log it. duration defaults to the trajectory's (40 s)."""
    duration = trajectory.duration if duration is None else duration
    n = int(round(duration / opts.Ts)) + 1
    sim = Simulator(scenario, plant, opts.Ts)
    side = ControlSide(scenario, opts, gains, vehicle=None)
    log = {k: np.zeros((n, w)) for k, w in
           (("q_true", 6), ("q_meas", 6), ("q_ref", 6), ("cmd", 4), ("estimate", 6), ("dist", 6))}
    t = np.array([step_time(k, opts.Ts) for k in range(n)])
    last = n
    for k in range(n):
        odom, _ = sim.measure()
        ref = trajectory.sample(sim.t)
        cmd, est, q_meas = side.step(odom, ref)
        x = sim.plant.state
        log["q_true"][k, :3] = x[0:3]
        log["q_true"][k, 3:] = x[6:9]
        log["q_meas"][k] = q_meas
        log["q_ref"][k, :3] = ref.position
        log["q_ref"][k, 3:] = side.controller.eta_ref
        log["cmd"][k] = cmd
        log["estimate"][k] = est
        log["dist"][k] = sim.true_disturbance(cmd)
        if stop_on_divergence and not np.all(np.abs(log["q_true"][k, :3] - ref.position) < 50.0):
            last = k + 1
            break
        if k < n - 1:
            sim.step(cmd)
    return RunLog(t[:last], log["q_true"][:last], log["q_meas"][:last], log["q_ref"][:last],
                  log["cmd"][:last], log["estimate"][:last], log["dist"][:last])
