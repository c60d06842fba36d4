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
"""What viz_node costs a lockstep flight: one-process runs with and without it, alternated
so that both see the same machine load; the ratio of the median wall seconds per step.

    .venv/bin/python bench/viz.py [--duration 20] [--repeats 3]
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

from rmfc_ros.core.flight import Flight
from rmfc_ros.ros import default_environment
from rmfc_ros.stack.inprocess import run_stack


def step_ms(viz: bool, duration: float) -> float:
    with tempfile.TemporaryDirectory() as d:
        info = run_stack(Flight(scenario="wind", duration=duration, viz=viz), Path(d) / "bag")
        assert info["done"], info
        return 1e3 * info["step_wall_s"] / info["steps"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    default_environment()
    runs = {False: [], True: []}
    for _ in range(args.repeats):
        for viz in (False, True):
            runs[viz].append(step_ms(viz, args.duration))
    without, with_viz = statistics.median(runs[False]), statistics.median(runs[True])
    print(f"without viz_node: {', '.join(f'{x:.2f}' for x in runs[False])} ms/step (median {without:.2f})")
    print(f"with viz_node:    {', '.join(f'{x:.2f}' for x in runs[True])} ms/step (median {with_viz:.2f})")
    print(f"ratio with / without: {with_viz / without:.2f}x")


if __name__ == "__main__":
    main()
