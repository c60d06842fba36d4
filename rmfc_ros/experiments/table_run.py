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
"""`rmfc table` as a job: its spec (TableSpec), the flights it makes (runs.table_runs),
flown on a process pool headless or through ROS (each worker on its own ROS domain),
then table.json, table.md and the plots (table.write, plots.plot_bags)."""
from __future__ import annotations

import multiprocessing as mp
import os
import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from rmfc_ros.core.control.factory import controllers
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments import table
from rmfc_ros.experiments.plots import plot_bags
from rmfc_ros.experiments.runs import (
    DEFAULT_RUNS,
    DEFAULT_SEED,
    NOISE_LEVELS,
    NOISE_RUNS,
    PROFILES,
    TABLE_SCENARIOS,
    fly_headless,
    table_runs,
)


@dataclass(frozen=True)
class TableSpec:
    """What `rmfc table` flies: scenarios x controllers x profiles, `runs` paired flights a
    cell, the noise curve (noise_levels x noise_runs), on base's vehicle and trajectory,
    with gains from `gains` (a directory, None: config/gains); headless or through ROS."""

    scenarios: tuple = TABLE_SCENARIOS
    controllers: tuple = field(default_factory=lambda: tuple(controllers()))
    runs: int = DEFAULT_RUNS
    profiles: tuple = PROFILES
    noise_levels: tuple = NOISE_LEVELS
    noise_runs: int = NOISE_RUNS
    seed: int = DEFAULT_SEED
    base: Flight = field(default_factory=Flight)
    gains: str | None = None
    headless: bool = False

    def __post_init__(self):
        for k in ("runs", "noise_runs"):
            if getattr(self, k) < 1:
                raise ConfigError(f"--{k.replace('_', '-')} must be at least 1, got {getattr(self, k)}")
        if any(not (0.0 <= x < 1.0) for x in self.noise_levels):
            raise ConfigError(f"--noise-levels must be in [0, 1) m/rad, got {list(self.noise_levels)}")
        for s in self.scenarios:
            self.base.replace(scenario=s)      # each loads

    @cached_property
    def flights(self) -> list:
        """The RunSpecs, made once (1,806 checked Flights for the full table: 1.5 s)."""
        return table_runs(self.scenarios, self.controllers, runs=self.runs, profiles=self.profiles,
                          noise_levels=self.noise_levels, noise_runs=self.noise_runs, seed=self.seed,
                          vehicle=self.base.vehicle, trajectory=self.base.trajectory, gains=self.gains)


def _init_ros_worker(base_domain: int, counter) -> None:
    """Each table worker flies on its own DDS domain, so parallel runs cannot hear each other."""
    with counter.get_lock():
        i = counter.value
        counter.value += 1
    os.environ["ROS_DOMAIN_ID"] = str((base_domain + 1 + i) % 101)


def run_table(spec: TableSpec, out: Path, workers: int, progress=None, command: str = "") -> dict:
    """Fly every flight of spec into out (bags through ROS), write the table and plots;
    progress(row) after each flight. Returns {"cells", "noise_curve", "meta"}."""
    runs = spec.flights
    if not spec.headless and out.exists() and any(out.rglob("*.mcap")):
        raise ConfigError(f"{out} already holds bags: give a new --out directory")
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    workers = max(1, min(workers, len(runs)))
    ctx = mp.get_context("spawn")
    if spec.headless:
        pool, fn, jobs = ctx.Pool(workers), fly_headless, runs
    else:
        from rmfc_ros.experiments.ros_route import fly_table_run  # deferred: `--headless` runs without ROS
        base = int(os.environ.get("ROS_DOMAIN_ID", "0"))
        pool = ctx.Pool(workers, initializer=_init_ros_worker, initargs=(base, ctx.Value("i", 0)))
        fn, jobs = fly_table_run, [(r, out) for r in runs]
    results = []
    with pool:
        for r in pool.imap(fn, jobs):
            results.append(r)
            if progress:
                progress(r)
    if not spec.headless:
        for scen in dict.fromkeys(r["scenario"] for r in results if r["profile"] == "full"):
            first = [r for r in results if r["scenario"] == scen and r["profile"] == "full" and r["run"] == 1]
            plot_bags([r["bag"] for r in first], out / "plots" / scen,
                      labels=[table.label(r["controller"]) for r in first])
    mode = "headless" if spec.headless else "ros-lockstep"
    meta = {"mode": mode, "flights": len(runs), "runs_per_cell": spec.runs, "profiles": list(spec.profiles),
            "noise_levels": list(spec.noise_levels), "noise_runs": spec.noise_runs, "seed": spec.seed,
            "vehicle": spec.base.vehicle, "trajectory": spec.base.trajectory, "gains": spec.gains or "config/gains",
            "wall_s": round(time.perf_counter() - t0, 2), "workers": workers, "command": command,
            "retries": sum(r.get("retries", 0) for r in results),
            "infrastructure_failures": sum(bool(r.get("infrastructure")) for r in results)}
    written = table.write(out, results, f"rmfc_ros table ({mode}) beside the paper's Table 3", meta)
    return {**written, "meta": meta}
