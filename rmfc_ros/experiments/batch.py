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
"""The closed loop of N flights at once: the batched plant (rmfc_ros.plant.paper_batch), the same
estimator and control laws as one flight (their arrays take a leading vehicle axis),
one trajectory sampled once per step, in the order closed_loop.simulate calls them.

    flights = [Flight(scenario="payload", noise_seed=s) for s in range(8)]
    out = fly_batch(flights)
    out.ise, out.isci, out.fitness, out.diverged, out.t_end     # each (N,)

Vehicle i of a batch equals closed_loop.simulate of the same case to 1e-9 m
(test_batch.py). Per vehicle: body (Vehicle), flying mass, model errors, gains, noise
seed, every disturbance parameter. Shared by the batch (else ConfigError): controller
and ControlOptions, trajectory, duration, the set of disturbance keys.
Metrics are accumulated on line (no (N, samples) log unless log=True).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rmfc_ros.core.control.factory import ControlOptions, load_gains, make_controller, make_estimator
from rmfc_ros.core.disturbances import batch_form
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import flight_seconds
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.rotations import body_rates_to_euler_rates
from rmfc_ros.core.scenario import Scenario
from rmfc_ros.core.timebase import n_samples, step_time
from rmfc_ros.core.trajectories import Trajectory, load_trajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import Vehicle, load_vehicle
from rmfc_ros.experiments.closed_loop import DIVERGED_M
from rmfc_ros.plant.paper_batch import BatchPlant


@dataclass
class Case:
    """One flight of a batch: its scenario (seeded), vehicle and gains (None: the file's)."""

    scenario: Scenario
    vehicle: Vehicle = field(default_factory=load_vehicle)
    gains: object = None

    @classmethod
    def of(cls, flight: Flight, gains=None) -> "Case":
        """The case of a Flight (its draws and noise seed applied)."""
        return cls(*flight.models(), gains)


@dataclass
class BatchResult:
    """Per flight (N,): ise [m^2 s], isci [N^2 s], fitness (eq. 35), diverged, t_end [s]
    (the last sample flown); log: dict of (N, n, .) arrays if asked for."""

    ise: np.ndarray
    isci: np.ndarray
    fitness: np.ndarray
    diverged: np.ndarray
    t_end: np.ndarray
    log: dict | None = None


def _stack_gains(gains: list):
    """One gains object whose fields are (N, 6) arrays (the laws broadcast over them)."""
    out = type(gains[0]).__new__(type(gains[0]))
    for k in vars(gains[0]):
        out.__dict__[k] = np.array([np.asarray(getattr(g, k), float) for g in gains])
    return out


class _Sensors:
    """The scenario's sensor effects of N vehicles, in YAML order."""

    def __init__(self, per_vehicle: list[list]):
        kinds = [[e for e in effects if e.KIND == "sensor"] for effects in per_vehicle]
        self.chain = [batch_form(type(col[0]))(list(col)) for col in zip(*kinds)] if kinds[0] else []

    def measure(self, *m):
        for s in self.chain:
            m = s.measure(*m)
        return m


def _sum(parts, kind):
    fns = [getattr(p, kind) for p in parts]
    if not fns:
        return None
    return fns[0] if len(fns) == 1 else (lambda t: sum(f(t) for f in fns))


def _euler_of_quaternion_round_trip(eta: np.ndarray) -> np.ndarray:
    """What an odometry quaternion gives back for angles eta (N, 3): psi wrapped to
    [-pi, pi) as quaternion_to_euler does (phi, theta stay within their ranges)."""
    out = eta.copy()
    out[:, 2] = np.arctan2(np.sin(eta[:, 2]), np.cos(eta[:, 2]))
    return out


def simulate_batch(cases: list[Case], opts: ControlOptions = ControlOptions(),
                   trajectory: Trajectory | None = None, duration: float | None = None,
                   log: bool = False) -> BatchResult:
    """Fly every case of the list at once and score each as closed_loop.simulate does."""
    if not cases:
        raise ConfigError("a batch needs at least one case")
    trajectory = trajectory or load_trajectory()
    duration = flight_seconds(duration, trajectory)
    keys = {tuple(c.scenario.disturbances) for c in cases}
    if len(keys) != 1:
        raise ConfigError(f"a batch shares its disturbance keys; got {sorted(keys)}")
    N, n, Ts = len(cases), n_samples(duration, opts.Ts), opts.Ts
    effects = [c.scenario.build() for c in cases]
    cols = [list(col) for col in zip(*effects)]      # one disturbance of every vehicle each
    acc = [batch_form(type(col[0]))(col) for col in cols if col[0].KIND == "acceleration"]
    air = [batch_form(type(col[0]))(col) for col in cols if col[0].KIND == "air"]
    sensors = _Sensors(effects)
    plant = BatchPlant([c.vehicle for c in cases], [c.vehicle.m * c.scenario.payload_mass_factor for c in cases],
                       accel=_sum(acc, "accel"), air=_sum(air, "air"))
    models = [NominalModel(c.scenario.controller_model(c.vehicle.model_params()), c.vehicle.model_params(),
                           c.vehicle.actuators()) for c in cases]
    model = NominalModel.stack(models)
    default = load_gains(opts.controller) if any(c.gains is None for c in cases) else None
    gains = _stack_gains([c.gains if c.gains is not None else default for c in cases])
    ctrl = make_controller(model, opts, gains, batch=N)
    est = make_estimator(model, opts, ctrl, batch=N)
    t = np.array([step_time(k, Ts) for k in range(n)])
    ise, isci, fit = np.zeros(N), np.zeros(N), np.zeros(N)
    alive = np.ones(N, bool)
    last = np.full(N, n - 1)
    e2_prev = f2_prev = None
    u_prev = None
    logs = ({k: np.zeros((N, n, w)) for k, w in (("q_true", 6), ("q_ref", 6), ("cmd", 4), ("estimate", 6))}
            if log else None)
    with np.errstate(all="ignore"):
        for k in range(n):
            x = plant.state
            pos, eta, vel, omega = sensors.measure(x[:, 0:3], x[:, 6:9], x[:, 3:6], x[:, 9:12])
            eta_m = _euler_of_quaternion_round_trip(eta)
            q = np.concatenate((pos, eta_m), 1)
            q_dot = np.concatenate((vel, body_rates_to_euler_rates(eta_m, omega)), 1)
            ref = trajectory.sample(t[k])
            e_hat = est.update(q, q_dot, u_prev) if est is not None else np.zeros((N, 6))
            # a vehicle whose numbers blew up has diverged (the scalar run raises there);
            # the others fly on: its rows are zeroed so the laws see finite numbers
            bad = ~(np.isfinite(q).all(1) & np.isfinite(q_dot).all(1) & np.isfinite(e_hat).all(1))
            if bad.any():
                q[bad], q_dot[bad], e_hat[bad] = 0.0, 0.0, 0.0
                last[bad & alive], alive[bad] = k, False
            cmd = ctrl.compute(q, q_dot, ref, e_hat)
            u_prev = cmd
            err = ref.position - x[:, 0:3]
            e2 = np.sum(err * err, 1)
            ea = ctrl.eta_ref - x[:, 6:9]
            f2 = e2 + np.sum(ea * ea, 1)
            if k:
                dt = t[k] - t[k - 1]
                ise += np.where(alive, 0.5 * (e2 + e2_prev) * dt, 0.0)
                fit += np.where(alive, 0.5 * (f2 + f2_prev) * dt, 0.0)
            if k < n - 1:
                isci += np.where(alive, cmd[:, 0] ** 2 * (t[k + 1] - t[k]), 0.0)
            if log:
                logs["q_true"][:, k] = np.concatenate((x[:, 0:3], x[:, 6:9]), 1)
                logs["q_ref"][:, k] = np.concatenate((np.broadcast_to(ref.position, (N, 3)), ctrl.eta_ref), 1)
                logs["cmd"][:, k], logs["estimate"][:, k] = cmd, e_hat
            e2_prev, f2_prev = e2, f2
            gone = alive & ~np.all(np.abs(err) < DIVERGED_M, 1)
            if gone.any():
                # the scalar run stops here: its ISCI has no interval for this sample
                isci -= np.where(gone & (k < n - 1), cmd[:, 0] ** 2 * (t[min(k + 1, n - 1)] - t[k]), 0.0)
                last[gone], alive[gone] = k, False
            if k < n - 1:
                plant.step(np.where(alive[:, None], cmd, 0.0), t[k], Ts)
    t_end = t[last]
    span = np.where(t_end > 0, t_end - t[0], 1.0)
    # the scalar ISCI is over the samples flown: the last flown sample's interval is not
    # counted (it is "never applied"), which the subtraction above did for diverged ones
    return BatchResult(ise, isci, fit / span, ~alive, t_end, logs)


def batch_key(flight: Flight) -> tuple:
    """What the flights of one batch share (fly_batch): controller, control options (their
    own or their gains file's), trajectory and duration [s]."""
    return (flight.controller, tuple(sorted(vars(flight.control_options()).items())), flight.trajectory,
            flight.seconds)


def fly_batch(flights: list[Flight], gains: list | None = None, log: bool = False) -> BatchResult:
    """Fly Flights as one batch: one law (two laws are two batches), its options,
    trajectory and duration shared (else a ConfigError naming what differs); scenarios,
    vehicles, seeds and draws may differ. gains: one gains object per flight (None: each
    flight's, Flight.gains)."""
    if not flights:
        raise ConfigError("a batch needs at least one flight")
    if any(f.plant != "paper" for f in flights):
        raise ConfigError("the batched core flies the paper plant; fly another plant's flights one by one "
                          "(experiments.closed_loop.fly)")
    keys = {batch_key(f) for f in flights}
    if len(keys) != 1:
        differ = [what for what, values in zip(("controller", "options", "trajectory", "duration"), zip(*keys))
                  if len(set(values)) > 1]
        laws = sorted({f.controller for f in flights})
        raise ConfigError(f"a batch flies one law with one set of options, one trajectory and one duration; these "
                          f"flights differ in {', '.join(differ)}" + (f" ({', '.join(laws)}): fly a batch per law"
                                                                      if len(laws) > 1 else ""))
    gains = [f.gains() if g is None else g for f, g in zip(flights, gains or [None] * len(flights))]
    first = flights[0]
    return simulate_batch([Case.of(f, g) for f, g in zip(flights, gains)], first.control_options(),
                          first.load_trajectory(), first.seconds, log=log)
