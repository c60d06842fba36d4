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
"""Soak: runs back to back across processes (lockstep), then realtime runs beside a CPU
hog, each scored from its bag. Reports per run: samples lost (expected minus recorded,
over every per-sample topic; must be 0), deadline misses, overruns, failsafes (0
without faults), and whether `rmfc score` calls the bag complete.

    .venv/bin/python bench/soak.py [--lockstep-runs 5] [--realtime-runs 2] [--duration 10]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rmfc_ros.bag.mcap_io import read_bag  # noqa: E402
from rmfc_ros.core.flight import Flight  # noqa: E402
from rmfc_ros.experiments.score import score_bag  # noqa: E402
from rmfc_ros.stack.processes import run_processes  # noqa: E402

TOPICS = ("/clock", "/odom", "/ground_truth/odom", "/reference", "/disturbance", "/cmd_wrench",
          "/ground_truth/disturbance", "/ground_truth/cmd_wrench")


def one(bag: Path, mode: str, duration: float, controller: str) -> dict:
    info = run_processes(Flight(controller=controller, duration=duration, mode=mode), bag, wall_timeout=300)
    s = score_bag(bag)
    n = int(round(duration / 0.01)) + 1
    counts = {t: len(m) for t, m in read_bag(bag, topics=list(TOPICS)).items()}
    lost = sum(max(0, n - counts.get(t, 0)) for t in TOPICS if t != "/disturbance" or controller != "bs")
    return {"mode": mode, "done": bool(info.get("done")), "samples_lost": lost,
            "deadline_misses": info.get("deadline_misses"), "overruns": info.get("overruns"),
            "failsafes": 0 if info.get("failsafe_t") is None else 1, "late_commands": info.get("late_commands"),
            "complete": s["complete"], "problems": s["problems"], "ise": s["ise"],
            "wall_s": round(info.get("wall_s", 0.0), 2)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lockstep-runs", type=int, default=5)
    ap.add_argument("--realtime-runs", type=int, default=2)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--controller", default="rmfc")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for i in range(a.lockstep_runs):
            rows.append(one(Path(d) / f"lockstep{i}", "lockstep", a.duration, a.controller))
        # one busy process per core minus one: the stack shares the machine with it
        hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                for _ in range(max(1, (os.cpu_count() or 2) - 1))]
        try:
            for i in range(a.realtime_runs):
                rows.append(one(Path(d) / f"realtime{i}", "realtime", a.duration, a.controller) | {"hog": len(hogs)})
        finally:
            for h in hogs:
                h.kill()
                h.wait()
    if a.json:
        print(json.dumps(rows, indent=2))
    else:
        print("| mode | done | samples lost | deadline misses | overruns | failsafes | late commands | bag complete |")
        print("|---|---|---|---|---|---|---|---|")
        for r in rows:
            mode = r["mode"] + (f" + {r['hog']} CPU hog" if r.get("hog") else "")
            print(f"| {mode} | {r['done']} | {r['samples_lost']} | {r['deadline_misses']} | {r['overruns']} | "
                  f"{r['failsafes']} | {r['late_commands']} | {r['complete']} {'; '.join(r['problems'])} |")
    bad = [r for r in rows if r["samples_lost"] or r["failsafes"] or not r["done"]]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
