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
"""ISE and ISCI of a run from its bag alone (rmfc score), and what the bag covers.

The score uses what the plant recorded of each sample: ground_truth/odom, and the
command it applied (ground_truth/cmd_wrench; cmd_wrench for bags without it), beside
the reference. The audit says whether the run is complete: the plant's last status in
diagnostics says it completed, every sample of its duration is in the bag, the file
was not cut and the recorder lost nothing. Anything else makes the score INCOMPLETE.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from rmfc_ros.bag.mcap_io import read_bag
from rmfc_ros.core import metrics
from rmfc_ros.core.safety import Limits, check_reference
from rmfc_ros.core.timebase import REALTIME_BUDGET, n_samples
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import decode as M
from rmfc_ros.ros.decode import statuses

LIMITS = Limits()     # what no node would have sent: the gates' bounds


def _first_per_stamp(msgs) -> tuple[dict, int]:
    """{stamp ns: first message of that stamp}, and how many later ones shared a stamp."""
    out, dups = {}, 0
    for _, m in msgs:
        ns = M.to_ns(m.header.stamp)
        if ns in out:
            dups += 1
        else:
            out[ns] = m
    return out, dups


def _custom_data(path) -> dict:
    meta = Path(path) / "metadata.yaml"
    try:
        return yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"].get("custom_data") or {}
    except Exception:
        return {}


def _statuses(data, topic) -> dict:
    """{node: (level, message, values)}: the last status of each node in the bag."""
    out = {}
    for _, m in data.get(topic, []):
        out.update(statuses(m))
    return out


GROUND_TRUTH = "/ground_truth/odom"


def vehicles(data: dict) -> list[str]:
    """The namespaces of the vehicles whose ground truth a bag holds ("" for one flown
    without a namespace), in name order."""
    return sorted(t[:-len(GROUND_TRUTH)] for t in data if t.endswith(GROUND_TRUTH))


def bag_series(path, namespace: str = "") -> dict:
    """Time-aligned arrays of a run: t (n,) [s], position and reference (n, 3) [m],
    yaw_reference (n,) [rad], u1 (n,) [N], cmd (n, 4) [N, N m], q_true (n, 6) [m, rad],
    estimate and true_disturbance (n, 6) where recorded (else None), `flight` (what the
    nodes' statuses say flew: controller, scenario, vehicle, trajectory, those recorded)
    and `audit` (see audit())."""
    truncated, accounts = [], []
    return _series(path, read_bag(path, truncated=truncated, problems=accounts), truncated, namespace, accounts)


def vehicle_series(path) -> list[tuple[str, dict]]:
    """(namespace, bag_series) of every vehicle in a bag, the bag read once."""
    truncated, accounts = [], []
    data = read_bag(path, truncated=truncated, problems=accounts)
    found = vehicles(data)
    if not found:
        raise ConfigError(f"{path}: no vehicle in the bag (no topic ending in {GROUND_TRUTH} has messages)")
    return [(ns, _series(path, data, truncated, ns, accounts)) for ns in found]


def _series(path, data: dict, truncated: list, namespace: str, accounts=()) -> dict:
    """accounts: where the bag's accounts of itself disagree with what it holds
    (mcap_io.accounts_problems): each makes it INCOMPLETE."""
    ns = namespace.rstrip("/")
    applied = f"{ns}/ground_truth/cmd_wrench" if data.get(f"{ns}/ground_truth/cmd_wrench") else f"{ns}/cmd_wrench"
    need = [f"{ns}/ground_truth/odom", f"{ns}/reference", applied]
    missing = [t for t in need if not data.get(t)]
    if missing:
        raise ConfigError(f"{path}: bag has no messages on {missing}")
    (truth, d_truth), (ref, d_ref), (cmd, d_cmd) = (_first_per_stamp(data[t]) for t in need)
    stamps, rows, unscorable = [], [], 0
    for s in sorted(set(truth) & set(ref) & set(cmd)):
        try:
            r = M.reference_from_msg(ref[s])
            row = (M.generalized_from_msg(truth[s])[0], M.wrench_from_msg(cmd[s]), r.position, r.yaw)
        except ValueError:
            unscorable += 1      # a message that does not decode, or holds NaN: never scored
            continue
        if check_reference(row[2], LIMITS):
            unscorable += 1      # a reference no trajectory node sends (1e308): never an ISE of inf
            continue
        stamps.append(s)
        rows.append(row)
    if len(stamps) < 2:
        raise ConfigError(f"{path}: fewer than two scorable samples with odometry, reference and command")
    q_true, cmds, refs, yaw_ref = (np.array(col) for col in zip(*rows))
    out = {"t": np.array(stamps) * 1e-9, "q_true": q_true, "position": q_true[:, :3],
           "reference": refs, "yaw_reference": yaw_ref, "u1": cmds[:, 0], "cmd": cmds}
    for key, topic in (("estimate", f"{ns}/disturbance"), ("true_disturbance", f"{ns}/ground_truth/disturbance")):
        msgs, _ = _first_per_stamp(data.get(topic, []))
        try:
            out[key] = (np.array([M.accel_from_msg(msgs[s]) for s in stamps])
                        if msgs and all(s in msgs for s in stamps) else None)
        except ValueError:
            out[key] = None
    out["odom_count"] = len(data.get(f"{ns}/odom", []))
    statuses = _statuses(data, f"{ns}/diagnostics")
    out["flight"] = {k: v[2][k] for k in ("controller", "scenario", "vehicle", "trajectory")
                     for name, v in statuses.items() if k in v[2] and name.startswith(f"{ns}/")}
    out["truncated"] = bool(truncated)
    out["audit"] = audit(stamps, statuses, _custom_data(path), bool(truncated),
                         {"ground_truth/odom": d_truth, "reference": d_ref, "cmd_wrench": d_cmd,
                          "cmd_wrench (on the wire)": _first_per_stamp(data.get(f"{ns}/cmd_wrench", []))[1]},
                         ns)
    if unscorable:
        out["audit"]["problems"].append(f"{unscorable} samples could not be scored (a message that does not "
                                        "decode, holds NaN, or a reference out of bounds)")
        out["audit"]["complete"] = False
    if accounts:
        out["audit"]["problems"] += list(accounts)
        out["audit"]["complete"] = False
    return out


def audit(stamps, status: dict, custom: dict, truncated: bool, duplicates: dict, ns: str = "") -> dict:
    """What a bag covers and how its run ended. problems: why it is INCOMPLETE (empty
    when complete). stamps: the scored samples [ns]."""
    plant = status.get(f"{ns}/plant_node", (None, "", {}))[2]
    problems = []
    outcome = plant.get("outcome")
    if outcome is None:
        problems.append("no plant status in the bag: the outcome of the run is unknown")
    elif outcome != "completed":
        problems.append(f"the run failed: {plant.get('reason', 'no reason recorded')}")
    period = float(plant.get("period", 0.01))
    step = int(round(period * 1e9))
    expected = int(plant.get("samples", 0)) or None
    if expected is None and outcome is not None:
        expected = n_samples(float(plant.get("duration", 0)), period)
    gaps = int(sum((b - a) // step - 1 for a, b in zip(stamps, stamps[1:]) if b - a > step))
    if gaps:
        problems.append(f"{gaps} samples missing between the first and the last")
    coverage = None
    if expected:
        coverage = len(stamps) / expected
        if len(stamps) < expected:
            problems.append(f"{len(stamps)} of {expected} samples")
    if truncated:
        problems.append("the bag file is cut short (read up to its last complete chunk)")
    lost = int(custom.get("rmfc.lost_messages", "0") or 0)
    if lost:
        problems.append(f"the recorder lost {lost} messages")
    if custom.get("rmfc.write_error"):
        problems.append(f"the recorder could not write: {custom['rmfc.write_error']}")
    problems += source_problems(custom, status, ns)
    for key, what in (("late_commands", "commands came after the next tick"), ("overruns", "periods overran")):
        n = int(plant.get(key, 0))
        if expected and n > REALTIME_BUDGET * expected:
            problems.append(f"{n} of {expected} {what} (realtime budget {REALTIME_BUDGET:.0%})")
    rejected = {name: {k: int(v) for k, v in vals.items() if ": " in k}
                for name, (_, _, vals) in status.items()}
    return {"outcome": outcome, "outcome_kind": plant.get("outcome_kind"), "reason": plant.get("reason"),
            "failsafe_t": plant.get("failsafe_t"), "expected_samples": expected, "coverage": coverage, "gaps": gaps,
            "duplicate_stamps": {k: v for k, v in duplicates.items() if v},
            "foreign_commands": int(plant.get("foreign_commands", 0)),
            "deadline_misses": int(plant.get("deadline_misses", 0)), "overruns": int(plant.get("overruns", 0)),
            "rejected": {n: r for n, r in rejected.items() if r}, "lost_messages": lost,
            "sample_gaps_recorder": int(custom.get("rmfc.sample_gaps", "0") or 0),
            "complete": not problems, "problems": problems}


# topics a run's samples come from, each written by one node (docs/architecture.md)
ONE_SOURCE = ("/clock", "odom", "ground_truth/odom", "reference", "disturbance", "cmd_wrench",
              "ground_truth/disturbance", "ground_truth/cmd_wrench")


def source_problems(custom: dict, status: dict, ns: str = "") -> list[str]:
    """Why the bag's samples or outcome may not be its stack's, from the publishers the
    recorder saw on each topic (metadata.yaml custom_data rmfc.publishers): two at once on
    a one-source topic, or on diagnostics a node with no status of its own, or more
    publishers at once than nodes with a status (a forged plant status; the count holds
    for one that left before the graph named it), or statuses the recorder refused as not
    from the publisher their name's first status came from (rmfc.forged_statuses: a node
    that took a gone plant's name). A bag from before the recorder kept them has none to
    judge by."""
    try:
        seen = json.loads(custom.get("rmfc.publishers", "") or "{}")
    except ValueError:
        return ["the recorder's list of publishers is unreadable"]
    out = []
    for t in ONE_SOURCE:
        topic = t if t.startswith("/") else f"{ns}/{t}"
        got = seen.get(topic, {})
        if got.get("at_once", 0) > 1:
            out.append(f"{topic} had {got['at_once']} publishers at once ({', '.join(got.get('nodes', []))}): "
                       "whose samples these are is not known")
    diag = seen.get(f"{ns}/diagnostics", {})
    strangers = sorted(set(diag.get("nodes", [])) - set(status))
    if strangers:
        out.append(f"{', '.join(strangers)} published diagnostics with no status of its own: the run's outcome may "
                   "not be the plant's")
    elif diag.get("at_once", 0) > len(status):
        out.append(f"{diag['at_once']} publishers on diagnostics at once, {len(status)} nodes with a status: the run's "
                   "outcome may not be the plant's")
    try:
        forged = json.loads(custom.get("rmfc.forged_statuses", "") or "{}")
    except ValueError:
        return [*out, "the recorder's count of refused statuses is unreadable"]
    for name, n in sorted(forged.items()):
        out.append(f"{n} statuses in the name of {name} came from another publisher than its own (refused by the "
                   "recorder): the bag's verdict is only that node's")
    return out


def score_series(s: dict, path="") -> dict:
    """ISE, ISCI of bag_series output, with its audit, and whether the law lost the flight
    (`lost`: why, by the tables' rule; empty if it did not)."""
    out = {"bag": str(path), "ise": metrics.ise(s["t"], s["position"], s["reference"]),
           "isci": metrics.isci(s["t"], s["u1"]), "samples": len(s["t"]),
           "t_end": float(s["t"][-1]), "truncated": s.get("truncated", False), **s["audit"]}
    out["lost"] = lost_because(out, float(s["t"][-1] - s["t"][0]))
    return out


def lost_because(r: dict, seconds: float) -> list[str]:
    """Why the law lost this flight, as `rmfc table` counts it (rmfc_ros.experiments.stats):
    its RMS position error over LOST_RMS_M, or a node's gates refused more messages than
    half its samples (a saturated command is flown, not refused). Empty: not lost."""
    out = []
    rms = metrics.rms_error(r["ise"], seconds)
    if not rms <= metrics.LOST_RMS_M:
        out.append(f"RMS position error {rms:.2f} m, over the tables' {metrics.LOST_RMS_M:g} m")
    for node, counts in sorted(r["rejected"].items()):
        n = sum(v for k, v in counts.items() if "saturated" not in k)
        if n > 0.5 * r["samples"]:
            out.append(f"the gates of {node} refused {n} messages in {r['samples']} samples")
    return out


def score_bag(path, namespace: str = "") -> dict:
    return score_series(bag_series(path, namespace), path)


def score_vehicles(path) -> list[dict]:
    """score_bag of every vehicle a bag holds, each with its `namespace`."""
    return [{**score_series(s, path), "namespace": ns} for ns, s in vehicle_series(path)]


def score_line(r: dict) -> str:
    """One bag's score and, if it is not a complete run, INCOMPLETE with why."""
    who = f" {r['namespace']}" if r.get("namespace") else ""
    line = (f"{r['bag']}{who}: ISE={r['ise']:.6f} m^2 s ISCI={r['isci']:.3f} N^2 s "
            f"({r['samples']} samples, {r['t_end']:.2f} s)")
    extras = []
    if r["foreign_commands"]:
        extras.append(f"{r['foreign_commands']} foreign commands ignored")
    for name, counts in r["rejected"].items():
        extras.append(f"{name} rejected {sum(counts.values())}")
    if r["duplicate_stamps"]:
        extras.append("duplicate stamps " + ", ".join(f"{k} {v}" for k, v in r["duplicate_stamps"].items()))
    if extras:
        line += " [" + "; ".join(extras) + "]"
    if r.get("lost"):
        line += " -- LOST: " + "; ".join(r["lost"])
    if not r["complete"]:
        line += " -- INCOMPLETE: " + "; ".join(r["problems"])
    return line


def report_lines(bag) -> list[tuple[str, bool]]:
    """(score_line, whether it counts: complete and not lost) of every vehicle of a bag:
    what a launch prints at its end and exits by."""
    return [(score_line(r), r["complete"] and not r["lost"]) for r in score_vehicles(bag)]
