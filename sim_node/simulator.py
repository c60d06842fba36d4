"""The simulator the plant node wraps: plant + scenario effects + sensors, one period a call.

    sim = Simulator(scenario, plant_params, Ts)
    odom, truth = sim.measure()        # at sim.t: measured (noisy) and true odometry
    sim.step(cmd)                       # hold cmd over [t, t + Ts], t += Ts
"""
from __future__ import annotations

import numpy as np

from rmfc_ros.core.model import ModelParams, NominalModel, generalized_input
from rmfc_ros.core.odometry import Odom, odom_from_state
from rmfc_ros.core.rotations import body_rates_to_euler_rates, thrust_direction
from rmfc_ros.core.scenario import Scenario
from rmfc_ros.core.timebase import step_time
from rmfc_ros.core.validation import require_positive
from sim_node.dynamics import PlantParams, Quadrotor
from rmfc_ros.core.disturbances.effects import SensorNoise, WindGust


class Simulator:
    def __init__(self, scenario: Scenario, params: PlantParams = PlantParams(), Ts: float = 0.01):
        self.scenario = scenario
        self.Ts = require_positive("Ts", Ts)
        self.wind = WindGust(**scenario.wind) if scenario.wind else None
        self.plant = Quadrotor(params, mass=params.m * scenario.payload_mass_factor, wind=self.wind)
        self.noise = SensorNoise(scenario.noise_amplitude, scenario.noise_seed)
        vehicle = ModelParams(params.m, params.Ix, params.Iy, params.Iz, params.g)
        self.nominal = NominalModel(scenario.controller_model(vehicle))
        self.k = 0
        self.last_cmd = np.array([self.nominal.params.m * params.g, 0.0, 0.0, 0.0])

    @property
    def t(self) -> float:
        return step_time(self.k, self.Ts)

    def measure(self) -> tuple[Odom, Odom]:
        """(measured, true) odometry at time t; the noise of eq. (37) is on pose only."""
        x = self.plant.state
        truth = odom_from_state(self.t, x[0:3], x[6:9], x[3:6], x[9:12])
        n = self.noise.sample()
        if not n.any():
            return truth, truth
        measured = odom_from_state(self.t, x[0:3] + n[:3], x[6:9] + n[3:], x[3:6], x[9:12])
        return measured, truth

    def true_disturbance(self, cmd) -> np.ndarray:
        """What the controller's nominal model misses now, shape (6,) [m/s^2, rad/s^2]:
        true q'' - F(q, q') - Bc u(cmd), for cmd held from t. The quantity dF^ estimates."""
        x = self.plant.state
        q_ddot = self.plant.generalized_acceleration(cmd, self.t)
        eta = x[6:9]
        eta_dot = body_rates_to_euler_rates(eta, x[9:12])
        q_dot = np.concatenate((x[3:6], eta_dot))
        nom = self.nominal
        return q_ddot - nom.drift(q_dot) - nom.input_gain * generalized_input(cmd, thrust_direction(eta))

    def step(self, cmd) -> None:
        """Hold cmd = (u1 [N], u2, u3, u4 [N m]) over one period; a non-finite command is
        refused (ValueError) and the caller holds the last good one."""
        cmd = np.asarray(cmd, dtype=float)
        if cmd.shape != (4,) or not np.isfinite(cmd).all():
            raise ValueError(f"command must be 4 finite numbers, got {cmd!r}")
        self.plant.step(cmd, self.t, self.Ts)
        self.last_cmd = cmd
        self.k += 1
