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
flown on a process pool, then table.json, table.md and the plots (table.write,
plots.plot_bags).

Routes (TableSpec.route):
- "protocol" (the default, `make run`): every flight on the batched core (the statistics),
  and the protocol flight of every cell (run 1) also through the ROS nodes into a bag,
  scored from it and compared with its headless twin (equal to 1e-9 or listed);
- "ros" (`--ros-all`): every flight through ROS, the statistics from the bags;
- "headless": the batched core alone.

A table is resumable: each finished flight is a line of OUT/rows.jsonl, so a run killed
and started again flies only what is missing (an unfinished flight's bag is moved to
OUT/failed/), and table.json is rewritten as flights finish. OUT must hold the same table
(OUT/spec.json) or be new; nothing in it is deleted.
"""
from __future__ import annotations

import json
import logging
import math
import multiprocessing as mp
import os
import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from rmfc_ros.core.control.factory import controllers
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.experiments import table
from rmfc_ros.experiments.batch import fly_batch
from rmfc_ros.experiments.plots import plot_bags
from rmfc_ros.experiments.runs import (
    DEFAULT_RUNS,
    DEFAULT_SEED,
    NOISE_LEVELS,
    NOISE_RUNS,
    PROFILES,
    TABLE_SCENARIOS,
    fly_headless,
    row_of,
    table_runs,
)

ROUTES = ("protocol", "ros", "headless")
BAG_MB_PER_S = 0.04     # [MB per s of flight] a table bag (zstd chunks, no viz): 186 MB for 126 flights of 40 s
EQUAL = 1e-9            # relative ISE difference within which a ROS flight equals its headless twin
log = logging.getLogger("rmfc_ros.table")


@dataclass(frozen=True)
class TableSpec:
    """What `rmfc table` flies: scenarios x controllers x profiles, `runs` paired flights a
    cell, the noise curve (noise_levels x noise_runs), on base's vehicle and trajectory,
    with gains from `gains` (a directory, None: each flight's, Flight.gains_path), by `route`
    (module doc)."""

    scenarios: tuple = TABLE_SCENARIOS
    controllers: tuple = field(default_factory=lambda: tuple(controllers()))
    runs: int = DEFAULT_RUNS
    profiles: tuple = PROFILES
    noise_levels: tuple = NOISE_LEVELS
    noise_runs: int = NOISE_RUNS
    seed: int = DEFAULT_SEED
    base: Flight = field(default_factory=Flight)
    gains: str | None = None
    route: str = "protocol"

    def __post_init__(self):
        if self.route not in ROUTES:
            raise ConfigError(f"route {self.route!r}: one of {', '.join(ROUTES)}")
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
                          vehicle=self.base.vehicle, trajectory=self.base.trajectory, gains=self.gains,
                          plant=self.base.plant, duration=self.base.duration)

    @property
    def ros_flights(self) -> list:
        """The RunSpecs flown through ROS: every one, run 1 of each cell, or none."""
        return {"ros": self.flights, "protocol": [r for r in self.flights if r.run == 1]}.get(self.route, [])

    @property
    def headless_flights(self) -> list:
        return [] if self.route == "ros" else self.flights

    def key(self) -> dict:
        """What makes two tables the same (OUT/spec.json)."""
        return {"scenarios": list(self.scenarios), "controllers": list(self.controllers), "runs": self.runs,
                "profiles": list(self.profiles), "noise_levels": list(self.noise_levels),
                "noise_runs": self.noise_runs, "seed": self.seed, "vehicle": self.base.vehicle,
                "trajectory": self.base.trajectory, "gains": self.gains, "route": self.route,
                **({"plant": self.base.plant} if self.base.plant != "paper" else {}),
                **({"duration": self.base.duration} if self.base.duration else {})}


def _default_gains(vehicle: str) -> str:
    """Where a table's laws took their gains when it was given none (Flight.gains_path)."""
    own = load_vehicle(vehicle).gains
    return f"config/gains/{own} (the vehicle's), else config/gains" if own else "config/gains"


def batch_groups(specs: list) -> list[list]:
    """RunSpecs in batches the batched core can fly together (one law, profile, scenario,
    options and gains each: a cell, or a law's noise curve)."""
    groups: dict = {}
    for s in specs:
        f = s.flight
        gains = None if s.gains is None else repr(sorted(vars(s.gains).items()))
        key = (f.scenario, f.controller, s.profile, tuple(sorted(f.options.items())), f.trajectory, f.seconds,
               f.vehicle, f.plant, gains)
        groups.setdefault(key, []).append(s)
    return list(groups.values())


def fly_group(specs: list) -> list[dict]:
    """The table rows of one batch (experiments.batch: each equals its scalar flight to 1e-9);
    another plant than the paper's flies its flights one by one (runs.fly_headless)."""
    if specs[0].flight.plant != "paper":
        return [fly_headless(s) for s in specs]
    res = fly_batch([s.flight for s in specs], gains=[s.gains for s in specs])
    return [row_of(s, float(res.ise[i]), float(res.isci[i]), diverged=bool(res.diverged[i]),
                   t_end=float(res.t_end[i])) for i, s in enumerate(specs)]


def _init_ros_worker(base_domain: int, counter, logs: Path) -> None:
    """Each table worker flies on its own DDS domain, so parallel runs cannot hear each
    other, and writes what its nodes print (rcutils logs to the process's stderr, not
    through Python logging) to logs/ros-worker-K.log, not across the progress bars."""
    with counter.get_lock():
        i = counter.value
        counter.value += 1
    os.environ["ROS_DOMAIN_ID"] = str((base_domain + 1 + i) % 101)
    logs.mkdir(parents=True, exist_ok=True)
    sink = open(logs / f"ros-worker-{i + 1}.log", "a", buffering=1)
    for fd in (1, 2):
        os.dup2(sink.fileno(), fd)


class Rows:
    """OUT/rows.jsonl: every finished flight's row, by route and name; add() appends one."""

    def __init__(self, out: Path):
        self.path = out / "rows.jsonl"
        self.rows = {"headless": {}, "ros": {}}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                try:
                    r = json.loads(line)
                except ValueError:      # the last line of a killed run may be cut
                    continue
                if "seconds" not in r:  # written before rows said their length: flown again
                    continue
                self.rows[r["route"]][r["name"]] = r

    def add(self, route: str, r: dict) -> None:
        r = {**r, "route": route}
        self.rows[route][r["name"]] = r
        with open(self.path, "a") as f:
            f.write(json.dumps(r) + "\n")


def _open(spec: TableSpec, out: Path) -> Rows:
    """OUT for this table: new, or holding the same one (resumed); a flight's bag without a
    row (the run was killed during it) is moved to OUT/failed/."""
    out.mkdir(parents=True, exist_ok=True)
    key, saved = spec.key(), out / "spec.json"
    if saved.exists() and json.loads(saved.read_text()) != key:
        raise ConfigError(f"{out} holds another table ({saved}): give a new --out, or the same options to resume")
    if not saved.exists() and any(out.rglob("*.mcap")):
        raise ConfigError(f"{out} already holds bags of something else: give a new --out directory")
    saved.write_text(json.dumps(key, indent=1))
    rows = Rows(out)
    for s in spec.ros_flights:
        bag = out / s.name()
        if bag.exists() and s.name() not in rows.rows["ros"]:
            kept = out / "failed" / f"{s.name()}.interrupted"
            kept.parent.mkdir(exist_ok=True)
            bag.rename(kept)
            log.warning(f"{s.name()}: its flight was cut short by the last run; bag kept in {kept}, flying it again")
    return rows


def plan(spec: TableSpec, rows: Rows) -> dict:
    """What is left to fly of the table, per route, and the disk its bags will take [MB]. A
    flight the stack failed on every attempt of an earlier run is flown again."""
    headless = [s for s in spec.headless_flights if s.name() not in rows.rows["headless"]]
    ros = [s for s in spec.ros_flights
           if s.name() not in rows.rows["ros"] or rows.rows["ros"][s.name()].get("infrastructure")]
    return {"headless": headless, "ros": ros, "bag_mb": sum(s.flight.seconds for s in ros) * BAG_MB_PER_S}


def run_table(spec: TableSpec, out: Path, workers: int, progress=None, command: str = "", on_plan=None) -> dict:
    """Fly what is left of spec's table into out, write the table and plots; on_plan(plan)
    before the first flight, progress(route, n) as a route's flights start (n = 0) and
    after each n of them ("headless" first, then "ros": their flights take very different
    times). Returns {"cells", "noise_curve", "meta"}."""
    rows = _open(spec, out)
    todo = plan(spec, rows)
    if on_plan:
        on_plan(todo)
    t0 = time.perf_counter()
    ctx = mp.get_context("spawn")
    last_write = [0.0]

    def finished(route, new):
        for r in new:
            rows.add(route, r)
        if progress:
            progress(route, len(new))
        if time.perf_counter() - last_write[0] > 5.0:      # table.json as flights finish
            last_write[0] = time.perf_counter()
            _write(spec, out, rows, t0, workers, command, json_only=True)

    if todo["headless"]:
        if progress:
            progress("headless", 0)
        groups = batch_groups(todo["headless"])
        n = max(1, min(workers, len(groups)))
        if n == 1:      # in this process: a spawned worker would import the core again first
            for group in groups:
                finished("headless", fly_group(group))
        else:
            with ctx.Pool(n) as pool:
                for new in pool.imap_unordered(fly_group, groups):
                    finished("headless", new)
    if todo["ros"]:
        from rmfc_ros.experiments.ros_route import fly_table_run  # deferred: `--headless` runs without ROS
        if progress:
            progress("ros", 0)
        base = int(os.environ.get("ROS_DOMAIN_ID", "0"))
        n = max(1, min(workers, len(todo["ros"])))
        with ctx.Pool(n, initializer=_init_ros_worker, initargs=(base, ctx.Value("i", 0), out / "logs")) as pool:
            for r in pool.imap(fly_table_run, [(s, out) for s in todo["ros"]]):
                if r.get("retries"):      # said here: the worker's own log goes to its file
                    log.warning(f"{r['name']}: flown again {r['retries']} times after an infrastructure failure"
                                + (f", every time ({r['infrastructure']}): reported, not scored"
                                   if r.get("infrastructure") else "") + f" (logs in {out / 'logs'})")
                finished("ros", [r])
    return _write(spec, out, rows, t0, workers, command)


def _compared(ros: list[dict], headless: dict) -> list[dict]:
    """ROS rows with their headless twin's ISE and whether they agree: the same ISE to
    EQUAL, or diverged on both routes."""
    out = []
    for r in ros:
        h = headless.get(r["name"])
        if h is not None and not r.get("infrastructure"):
            # diverged on both routes is the same result (a diverged flight ranks worst): its
            # ISE stops at different points, the 50 m rule headless, the first gate through ROS
            same = (r["diverged"] and h["diverged"]) or (
                r["diverged"] == h["diverged"] and math.isfinite(r["ise"])
                and abs(r["ise"] - h["ise"]) <= EQUAL * max(abs(h["ise"]), 1e-12))
            r = {**r, "headless_ise": h["ise"], "headless_diverged": h["diverged"], "equal_to_headless": bool(same)}
        out.append(r)
    return out


def _write(spec: TableSpec, out: Path, rows: Rows, t0: float, workers: int, command: str,
           json_only: bool = False) -> dict:
    order = [s.name() for s in spec.flights]
    stats_route = "ros" if spec.route == "ros" else "headless"
    results = [rows.rows[stats_route][n] for n in order if n in rows.rows[stats_route]]
    ros = [rows.rows["ros"][s.name()] for s in spec.ros_flights if s.name() in rows.rows["ros"]]
    ros = _compared(ros, rows.rows["headless"]) if spec.route == "protocol" else ros
    meta = {"mode": {"protocol": "headless statistics, protocol flights through ROS", "ros": "ros-lockstep",
                     "headless": "headless"}[spec.route],
            "flights": len(results), "planned": len(spec.flights), "ros_flights": len(ros),
            "runs_per_cell": spec.runs, "profiles": list(spec.profiles), "noise_levels": list(spec.noise_levels),
            "noise_runs": spec.noise_runs, "seed": spec.seed, "vehicle": spec.base.vehicle,
            "trajectory": spec.base.trajectory, "gains": spec.gains or _default_gains(spec.base.vehicle),
            "wall_s": round(time.perf_counter() - t0, 2), "workers": workers, "command": command,
            "retries": sum(r.get("retries", 0) for r in ros),
            "infrastructure_failures": sum(bool(r.get("infrastructure")) for r in ros),
            "equal_to_headless": sum(bool(r.get("equal_to_headless")) for r in ros)}
    if json_only:
        table.write_json(out, results, meta, ros)
        return {}
    for scen in dict.fromkeys(r["scenario"] for r in ros if r["profile"] == "full"):
        first = [r for r in ros if r["scenario"] == scen and r["profile"] == "full" and r["run"] == 1
                 and not r.get("infrastructure")]
        plot_bags([r["bag"] for r in first], out / "plots" / scen, labels=[table.label(r["controller"]) for r in first])
    written = table.write(out, results, f"rmfc_ros table ({meta['mode']}) beside the paper's Table 3", meta, ros)
    return {**written, "meta": meta}
