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
"""Headless speed: real-time factor (simulated s per wall s) of one 40 s run per
controller, beside the plant alone (the floor: same steps, no controller), and how the
throughput scales with the number of runs on a process pool.

    .venv/bin/python bench/headless.py [--repeat 3]
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import time

import numpy as np

from rmfc_ros.core.control.factory import ControlOptions, controllers
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.experiments.closed_loop import simulate
from rmfc_ros.plant.simulator import Simulator

DURATION = 40.0


def plant_only() -> float:
    sim = Simulator(load_scenario("basic"))
    hover = np.array([0.429 * 9.81, 0, 0, 0])
    t0 = time.perf_counter()
    for _ in range(int(DURATION / sim.Ts)):
        sim.measure()
        sim.step(hover)
    return time.perf_counter() - t0


def one_run(controller: str) -> float:
    t0 = time.perf_counter()
    simulate(load_scenario("basic"), ControlOptions(controller=controller))
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"# headless benchmark, {DURATION:.0f} s flights, best of {args.repeat}, {os.cpu_count()} cores")
    floor = min(plant_only() for _ in range(args.repeat))
    print(f"plant only (floor)  wall {floor:.3f} s  RTF {DURATION / floor:7.1f}x")
    for c in controllers():
        w = min(one_run(c) for _ in range(args.repeat))
        print(f"{c:18s}  wall {w:.3f} s  RTF {DURATION / w:7.1f}x  ({w / floor:.2f}x the floor)")
    print("# scaling: n runs of rmfc on a pool of min(n, cores) workers")
    for n in (1, 2, 4, 8):
        workers = min(n, os.cpu_count() or 1)
        with mp.get_context("spawn").Pool(workers) as pool:
            pool.map(one_run, ["bs"] * workers)   # warm the workers' imports
            t0 = time.perf_counter()
            pool.map(one_run, ["rmfc"] * n)
            w = time.perf_counter() - t0
        print(f"n={n}  workers={workers}  wall {w:.2f} s  aggregate RTF {n * DURATION / w:7.1f}x")


if __name__ == "__main__":
    main()
