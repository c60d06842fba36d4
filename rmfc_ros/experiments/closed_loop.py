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
"""The whole experiment without ROS: the same core pieces, called in the order the
lockstep nodes call them (docs/architecture.md, "Time"), so a ROS run can reproduce it exactly.

Per step k (t_k = k Ts, k = 0..n): the plant measures (odom_k, truth_k); the trajectory
gives ref_k; the estimator takes odom_k and the input applied over the last period; the
controller turns (odom_k, ref_k, estimate_k) into cmd_k; the plant holds cmd_k to t_{k+1}.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core import metrics
from rmfc_ros.core.control.factory import ControlOptions, make_controller, make_estimator
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import flight_seconds
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.odometry import generalized_from_odom
from rmfc_ros.core.scenario import Scenario
from rmfc_ros.core.timebase import n_samples, step_time
from rmfc_ros.core.trajectories import Trajectory, load_trajectory
from rmfc_ros.core.vehicles import Vehicle, load_vehicle
from rmfc_ros.plant.simulator import Simulator


@dataclass
class RunLog:
    """Arrays of one run, n = number of samples: t (n,); q_true, q_meas (n, 6);
    q_ref (n, 6) (the position reference and the attitude reference the cascade
    commanded, filtered eta_r); cmd (n, 4);
    estimate, true_disturbance (n, 6)."""

    t: np.ndarray
    n_planned: int
    q_true: np.ndarray
    q_meas: np.ndarray
    q_ref: np.ndarray
    cmd: np.ndarray
    estimate: np.ndarray
    true_disturbance: np.ndarray

    @property
    def diverged(self) -> bool:
        """True if the run stopped before its last planned sample."""
        return len(self.t) < self.n_planned

    def ise(self) -> float:
        return metrics.ise(self.t, self.q_true[:, :3], self.q_ref[:, :3])

    def isci(self) -> float:
        return metrics.isci(self.t, self.cmd[:, 0])

    def fitness(self) -> float:
        return metrics.fitness(self.t, self.q_true, self.q_ref)


class ControlSide:
    """Estimator + controller, fed as the controller node and estimator node are."""

    def __init__(self, scenario: Scenario, opts: ControlOptions, gains=None,
                 vehicle: Vehicle | None = None):
        vehicle = vehicle or load_vehicle()
        design = vehicle.model_params()
        self.model = NominalModel(scenario.controller_model(design), design, vehicle.actuators())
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


DIVERGED_M = 50.0   # [m] of tracking error that ends a headless run as diverged


def simulate(scenario: Scenario, opts: ControlOptions = ControlOptions(), gains=None,
             vehicle: Vehicle | None = None, trajectory: Trajectory | None = None,
             duration: float | None = None, stop_on_divergence: bool = True, plant: str = "paper") -> RunLog:
    """Fly one run headless and log it: the vehicle (default ardrone) is both the body
    flown (by `plant`, core.flight.PLANTS) and, with the scenario's model errors, the
    controller's nominal model. duration [s]: None or 0 = the trajectory's (default: the
    square, 40 s). gains None: config/gains/<controller>.yaml's, the file ControlOptions
    took its options from; fly(Flight) flies the vehicle's own (flight.resolve_gains)."""
    vehicle = vehicle or load_vehicle()
    trajectory = trajectory or load_trajectory()
    duration = flight_seconds(duration, trajectory)
    n = n_samples(duration, opts.Ts)
    sim = Simulator(scenario, vehicle, opts.Ts, plant)
    side = ControlSide(scenario, opts, gains, vehicle)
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
        if stop_on_divergence and not np.all(np.abs(log["q_true"][k, :3] - ref.position) < DIVERGED_M):
            last = k + 1
            break
        if k < n - 1:
            sim.step(cmd)
    return RunLog(t[:last], n, log["q_true"][:last], log["q_meas"][:last], log["q_ref"][:last],
                  log["cmd"][:last], log["estimate"][:last], log["dist"][:last])


def fly(flight: Flight, gains=None, stop_on_divergence: bool = True) -> RunLog:
    """Fly a Flight headless: its scenario and vehicle with the draws applied, its
    trajectory for flight.seconds. gains: a gains object (None: the flight's gains file)."""
    scenario, vehicle = flight.models()
    return simulate(scenario, flight.control_options(), flight.gains() if gains is None else gains,
                    vehicle=vehicle, trajectory=flight.load_trajectory(), duration=flight.seconds,
                    stop_on_divergence=stop_on_divergence, plant=flight.plant)
