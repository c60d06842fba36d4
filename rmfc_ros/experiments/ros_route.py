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
"""Flights through the ROS nodes, scored from their bags: one flight for `rmfc run`
(fly_one), and a flight of `rmfc table` (fly_table_run, a pool's job). The only
experiments module that needs rclpy: the headless route imports none of it."""
from __future__ import annotations

import logging
import math
import time
from pathlib import Path

from rmfc_ros.bag.mcap_io import check_new_bag
from rmfc_ros.core.flight import Flight
from rmfc_ros.experiments.runs import estimate_rms_error, row_of
from rmfc_ros.experiments.score import bag_series, score_bag, score_series
from rmfc_ros.stack.inprocess import run_stack
from rmfc_ros.stack.params import flight_files
from rmfc_ros.stack.processes import run_processes
from sim_node.supervisor import INFRASTRUCTURE, VEHICLE

# Infrastructure failures of one flight flown again (each said in the log) before its row
# reports one: never a law's result (stats.summarize leaves such a flight out).
RETRIES = 2
log = logging.getLogger("rmfc_ros.table")


def default_bag(flight: Flight) -> Path:
    return Path(f"bags/{flight.scenario}-{flight.controller}-{time.strftime('%Y%m%d-%H%M%S')}")


def fly_one(flight: Flight, bag: Path, processes: bool = False, params_files: tuple = ()) -> dict:
    """{"run": what the stack returned, "score": rmfc score's result, or None if the run
    did not finish}. The bag must be new (ConfigError otherwise, before any node starts)."""
    check_new_bag(bag)
    run = (run_processes if processes else run_stack)(flight, bag, params_files=params_files)
    return {"run": run, "score": score_bag(bag) if run["done"] else None}


def infrastructure_failure(info: dict) -> str | None:
    """Why a run failed for the stack's sake (a node lost, the recorder unable to write, no
    ending within the wall timeout), or None if it flew or the law failed it."""
    if info.get("outcome_kind") == INFRASTRUCTURE:
        return info.get("error") or "infrastructure failure"
    if info.get("outcome_kind") is None:
        return info.get("error") or "the run never ended (wall timeout)"
    if (info.get("recorder") or {}).get("write_error"):
        return f"the recorder could not write: {info['recorder']['write_error']}"
    return None


def fly_table_run(job) -> dict:
    """Fly (RunSpec, out dir) through the ROS stack into DIR/<name>, score it from the bag.
    The drawn scenario and vehicle are files in DIR/inputs, beside the gains of a profile
    that changes them: what the nodes read is on disk with the bags. A run that failed for
    the stack's sake is flown again up to RETRIES times (its bag kept in DIR/failed/ for a
    look, never scored); the row counts the retries and, if every attempt failed so,
    carries `infrastructure` (the reason) and no ISE."""
    spec, out = job
    bag = out / spec.name()
    flight = flight_files(spec.flight.replace(viz=False), out / "inputs", spec.name(), spec.gains)
    for attempt in range(RETRIES + 1):
        info = run_stack(flight, bag)   # viz off: the table scores its bags; what a viewer draws is not needed
        why = infrastructure_failure(info)
        if why is None:
            break
        kept = out / "failed" / f"{spec.name()}.attempt{attempt + 1}"
        kept.parent.mkdir(parents=True, exist_ok=True)
        if bag.exists():
            bag.rename(kept)
        log.warning(f"{spec.name()}: infrastructure failure ({why}); bag kept in {kept}"
                    + (f"; flying it again ({attempt + 1} of {RETRIES})" if attempt < RETRIES else
                       "; no retry left: the flight is reported, not scored"))
    if why is not None:
        return row_of(spec, math.nan, math.nan, bag=str(kept), diverged=False, infrastructure=why,
                      retries=RETRIES, t_end=math.nan)
    series = bag_series(bag)
    s = score_series(series, bag)   # what `rmfc score` computes, from one read of the bag
    return row_of(spec, s["ise"], s["isci"], bag=str(bag), diverged=info.get("outcome_kind") == VEHICLE,
                  t_end=s["t_end"], retries=attempt, deadline_misses=info["deadline_misses"],
                  delta_f_rms=estimate_rms_error(series["estimate"], series["true_disturbance"]))
