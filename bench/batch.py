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
"""Batched core speed: vehicle-seconds simulated per wall second for N vehicles at once,
beside the scalar core (one flight after another) and the batched plant alone (the
floor: the same steps with a fixed hover command), and memory per vehicle.

    .venv/bin/python bench/batch.py [--duration 10] [--controller rmfc] [--sizes 1 10 100 1000 10000] [--json]

Each N flies the payload scenario with N different seeds and masses (uniform 1.2-1.8 x),
R-MFC by default, on the square. Memory: the peak traced by tracemalloc during a 1 s
batch of its own (tracing slows Python down), divided by N.
"""
from __future__ import annotations

import argparse
import json
import os
import time
import tracemalloc

import numpy as np

from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.timebase import n_samples, step_time
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.experiments.batch import Case, simulate_batch
from rmfc_ros.experiments.closed_loop import simulate
from rmfc_ros.plant.paper_batch import BatchPlant


def make_cases(n: int, offset: int = 0) -> list[Case]:
    """Cases offset .. offset + n - 1 of the benchmark's population (seed = index)."""
    rng = np.random.default_rng(7)
    masses = rng.uniform(1.2, 1.8, offset + n)[offset:]
    base = load_scenario("payload")
    v = load_vehicle("ardrone")
    from dataclasses import replace
    return [Case(replace(base, payload_mass_factor=float(f), seed=offset + i), v) for i, f in enumerate(masses)]


def _chunk(job) -> float:
    n, offset, duration, controller = job
    cases = make_cases(n, offset)
    simulate_batch(cases, ControlOptions(controller=controller), SquareTrajectory(duration=duration), duration=duration)
    return n


def parallel(n: int, duration: float, controller: str, workers: int) -> float:
    """Wall s of n flights split into `workers` batches on as many processes (warmed)."""
    import multiprocessing as mp
    with mp.get_context("spawn").Pool(workers) as pool:
        pool.map(_chunk, [(2, 0, 0.05, controller)] * workers)
        jobs = [(n // workers + (i < n % workers), i * (n // workers), duration, controller) for i in range(workers)]
        t0 = time.perf_counter()
        pool.map(_chunk, jobs)
        return time.perf_counter() - t0


def batched(n: int, duration: float, controller: str) -> float:
    """Wall s of n flights in one batch."""
    cases = make_cases(n)
    traj = SquareTrajectory(duration=duration)
    t0 = time.perf_counter()
    simulate_batch(cases, ControlOptions(controller=controller), traj, duration=duration)
    return time.perf_counter() - t0


def peak_bytes(n: int, controller: str) -> float:
    """Peak traced bytes of a 1 s batch of n (tracemalloc slows Python down: a run of its own)."""
    cases = make_cases(n)
    tracemalloc.start()
    simulate_batch(cases, ControlOptions(controller=controller), SquareTrajectory(duration=1.0), duration=1.0)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def floor(n: int, duration: float) -> float:
    """Wall s of the batched plant alone, hover command, the same number of steps."""
    cases = make_cases(n)
    plant = BatchPlant([c.vehicle for c in cases], [c.vehicle.m * c.scenario.payload_mass_factor for c in cases])
    hover = np.stack([plant.mass * plant.g, np.zeros(n), np.zeros(n), np.zeros(n)], 1)
    steps = n_samples(duration, 0.01) - 1
    t0 = time.perf_counter()
    for k in range(steps):
        plant.step(hover, step_time(k, 0.01), 0.01)
    return time.perf_counter() - t0


def scalar(duration: float, controller: str, runs: int = 3) -> float:
    """Wall s per flight of the scalar core."""
    cases = make_cases(runs)
    traj = SquareTrajectory(duration=duration)
    t0 = time.perf_counter()
    for c in cases:
        simulate(c.scenario, ControlOptions(controller=controller), vehicle=c.vehicle, trajectory=traj,
                 duration=duration)
    return (time.perf_counter() - t0) / runs


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--controller", default="rmfc")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 10, 100, 1000, 10000])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="processes of the parallel row (each flies N / workers)")
    args = ap.parse_args()
    d = args.duration
    s = scalar(d, args.controller)
    rows = []
    for n in args.sizes:
        wall, peak = batched(n, d, args.controller), peak_bytes(n, args.controller)
        fl = floor(n, d)
        rows.append({"n": n, "wall_s": wall, "vehicle_seconds_per_second": n * d / wall,
                     "floor_vehicle_seconds_per_second": n * d / fl, "ratio_to_floor": wall / fl,
                     "bytes_per_vehicle": peak / n})
    par = []
    if args.workers > 1:
        for n in args.sizes:
            if n >= 100 * args.workers:
                wall = parallel(n, d, args.controller, args.workers)
                par.append({"n": n, "workers": args.workers, "wall_s": wall,
                            "vehicle_seconds_per_second": n * d / wall})
    out = {"controller": args.controller, "duration_s": d, "cores": os.cpu_count(),
           "scalar_vehicle_seconds_per_second": d / s, "rows": rows, "parallel": par,
           "best_vehicle_seconds_per_second": max(r["vehicle_seconds_per_second"] for r in rows + par)}
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(f"# batched core, {args.controller}, payload with random masses, {d:g} s flights, one process")
    print(f"scalar core: {d / s:8.1f} vehicle-s/s ({s:.3f} s per flight)")
    print("      N   veh-s/s   floor veh-s/s   x floor   KiB/vehicle")
    for r in rows:
        print(f"{r['n']:7d} {r['vehicle_seconds_per_second']:9.1f} {r['floor_vehicle_seconds_per_second']:15.1f} "
              f"{r['ratio_to_floor']:9.2f} {r['bytes_per_vehicle'] / 1024:13.1f}")
    for r in par:
        print(f"{r['n']:7d} {r['vehicle_seconds_per_second']:9.1f}   on {r['workers']} processes of N / {r['workers']}")
    print(f"best: {out['best_vehicle_seconds_per_second']:.0f} vehicle-seconds per second")


if __name__ == "__main__":
    main()
