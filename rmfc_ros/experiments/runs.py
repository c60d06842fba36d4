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
"""The paper's experiment as a list of paired runs (`rmfc table`).

Every scenario x controller x profile is a cell of `runs` flights. Run i of a scenario is
the same flight for every controller and profile (a paired design): noise seed i, and
the flying mass and the true inertia each drawn uniformly within +-MODEL_SPREAD of the
scenario's (the controller keeps its nominal model, so its model error is the scenario's
plus the draw). Profiles: "full" (chi_r'' feed-forward, each law's own estimator) and
"as printed" (eq. 31 without chi_r'' for every law, and R-MFC with the literal eq. 8
estimator, docs/paper/READING.md). The noise curve adds `noise_runs` flights of the basic scenario
at each Nc of `noise_levels`, full profile.
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rmfc_ros.core.control.factory import controllers as controllers_registered
from rmfc_ros.core.control.factory import load_gains
from rmfc_ros.core.control.laws.rmfc import RMFCGains
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, load_vehicle
from rmfc_ros.experiments.closed_loop import fly
from rmfc_ros.experiments.paper import PAPER_SCENARIOS

TABLE_SCENARIOS = PAPER_SCENARIOS + ("payload100",)
PROFILES = ("full", "as printed")
LITERAL_KAPPA_FACTOR = 3.0   # kappa = 3 Bc: the literal mode's stable range for N = 11
MODEL_SPREAD = 0.1           # mass and inertia drawn within +-10 % of the scenario's
DEFAULT_RUNS = 20
DEFAULT_SEED = 2017
NOISE_LEVELS = (0.01, 0.02, 0.03, 0.04, 0.05, 0.06)   # eq. 37's Nc [m, rad]; the paper's is 0.02
NOISE_RUNS = 3
CURVE = "noise curve"        # the `profile` of the noise-curve flights


@dataclass(frozen=True)
class RunSpec:
    """One flight of the table: its Flight (draws included), profile, run index, and the
    gains object of its profile (None: the flight's gains file)."""

    flight: Flight
    profile: str = "full"
    run: int = 1
    gains: object = None

    @property
    def scenario(self) -> str:
        return self.flight.scenario

    @property
    def controller(self) -> str:
        return self.flight.controller

    def name(self) -> str:
        f = self.flight
        p = "" if self.profile == "full" else "-" + self.profile.replace(" ", "_")
        nc = f"-Nc{f.draws['noise_amplitude']:g}" if self.profile == CURVE else ""
        where = "".join(f"-{Path(x).stem}" for x, d in ((f.vehicle, DEFAULT_VEHICLE),
                                                        (f.trajectory, DEFAULT_TRAJECTORY)) if x != d)
        return f"{f.scenario}-{f.controller}{p}{nc}-run{self.run:02d}{where}"


def row(scenario: str, controller: str, ise: float, isci: float, profile: str = "full", **extra) -> dict:
    """One flight's entry of table.json."""
    return {"scenario": scenario, "controller": controller, "profile": profile, "ise": ise, "isci": isci, **extra}


def as_printed(controller: str, gains=None, vehicle: str = DEFAULT_VEHICLE) -> tuple[dict, object]:
    """(options, gains) of a law's "as printed" profile: no chi_r'' (eq. 31); for R-MFC
    also the literal eq. 8 estimator with kappa = 3 Bc, Bc = M^-1 of `vehicle` (the one
    the flight flies), and 11-sample windows (its stable range). MFC keeps its aligned
    estimator: its literal one diverges with every gains file here (README, Choices)."""
    if controller != "rmfc":
        return {"feedforward": False}, gains
    kappa = tuple(LITERAL_KAPPA_FACTOR * NominalModel(load_vehicle(vehicle).model_params()).input_gain)
    base = gains or Flight(controller="rmfc", vehicle=vehicle).gains()
    return ({"feedforward": False, "estimator_mode": "literal", "window_position": 11, "window_attitude": 11},
            RMFCGains(K_ES=tuple(base.K_ES), K_DI=tuple(base.K_DI), kappa=kappa))


def model_draws(scenario: str, runs: int, seed: int = DEFAULT_SEED) -> list[dict]:
    """The drawn parameters of runs 1..runs of a scenario: its own stream, so a cell's
    flights do not depend on which other scenarios the table has, and run i's draw does
    not depend on `runs` (a table of 2 runs flies the first 2 of a table of 20)."""
    rng = np.random.default_rng([seed, zlib.crc32(scenario.encode())])
    mj = rng.uniform(1 - MODEL_SPREAD, 1 + MODEL_SPREAD, (runs, 2))
    return [{"mass_factor": float(m), "inertia_factor": float(j), "noise_seed": i + 1}
            for i, (m, j) in enumerate(mj)]


def table_runs(scenarios=TABLE_SCENARIOS, controllers=None, runs: int = DEFAULT_RUNS,
               profiles=PROFILES, noise_levels=NOISE_LEVELS, noise_runs: int = NOISE_RUNS,
               seed: int = DEFAULT_SEED, vehicle: str = DEFAULT_VEHICLE,
               trajectory: str = DEFAULT_TRAJECTORY, gains: str | Path | None = None,
               plant: str = "paper", duration: float = 0.0) -> list[RunSpec]:
    """Every scenario x controller (default: every registered one) x profile, `runs`
    paired flights each, then the noise curve (module docstring), on `plant`
    (core.flight.PLANTS), each `duration` s long (0: the trajectory's). gains: a directory
    of <controller>.yaml files (None: each flight's, Flight.gains_path)."""
    controllers = list(controllers or controllers_registered())
    files = {c: str(Path(gains) / f"{c}.yaml") if gains else "" for c in controllers}
    given = {c: load_gains(c, files[c]) if gains else None for c in controllers}
    out = []
    base = {"vehicle": vehicle, "trajectory": trajectory, "plant": plant, "duration": duration}
    for s in scenarios:
        for i, d in enumerate(model_draws(s, runs, seed), start=1):
            for profile in profiles:
                for c in controllers:
                    opts, g = as_printed(c, given[c], vehicle) if profile == "as printed" else ({}, given[c])
                    out.append(RunSpec(Flight(scenario=s, controller=c, options=opts, draws=d, gains_file=files[c],
                                              **base), profile, i, g))
    for nc in noise_levels:
        for i, d in enumerate(model_draws(f"noise {nc:g}", noise_runs, seed), start=1):
            for c in controllers:
                flight = Flight(scenario="basic", controller=c, draws={**d, "noise_amplitude": float(nc)},
                                gains_file=files[c], **base)
                out.append(RunSpec(flight, CURVE, i, given[c]))
    return out


def estimate_rms_error(estimate, true) -> list[float] | None:
    """RMS of (estimate - true disturbance), (n, 6) each, per generalized coordinate (the
    estimate lags by the estimator's delay; not compensated). None without an estimate."""
    if estimate is None or true is None or not np.any(estimate):
        return None
    return [float(v) for v in np.sqrt(np.mean((estimate - true) ** 2, axis=0))]


def row_of(spec: RunSpec, ise: float, isci: float, **extra) -> dict:
    f = spec.flight
    return row(f.scenario, f.controller, ise, isci, spec.profile, run=spec.run, vehicle=f.vehicle,
               trajectory=f.trajectory, name=spec.name(), seconds=f.seconds, **f.draws, **extra)


def fly_headless(spec: RunSpec) -> dict:
    """Fly one RunSpec headless and return its table row."""
    log = fly(spec.flight, spec.gains)
    return row_of(spec, log.ise(), log.isci(), diverged=log.diverged, t_end=float(log.t[-1]),
                  delta_f_rms=estimate_rms_error(log.estimate, log.true_disturbance))
