"""ISE and ISCI of a run from its bag alone (rmfc score)."""
from __future__ import annotations

import numpy as np

from rmfc_ros import messages as M
from rmfc_ros import metrics
from rmfc_ros.bag import read_bag
from rmfc_ros.validation import ConfigError


def bag_series(path, namespace: str = "") -> dict:
    """Time-aligned arrays of a run: t (n,), position and reference (n, 3), u1 (n,),
    q_true (n, 6), estimate and true_disturbance (n, 6) where recorded (else None)."""
    ns = namespace.rstrip("/")
    truncated = []
    data = read_bag(path, truncated=truncated)
    need = [f"{ns}/ground_truth/odom", f"{ns}/reference", f"{ns}/cmd_wrench"]
    missing = [t for t in need if not data.get(t)]
    if missing:
        raise ConfigError(f"{path}: bag has no messages on {missing}")
    truth = {M.to_ns(m.header.stamp): m for _, m in data[need[0]]}
    ref = {M.to_ns(m.header.stamp): m for _, m in data[need[1]]}
    cmd = {M.to_ns(m.header.stamp): m for _, m in data[need[2]]}
    stamps = sorted(set(truth) & set(ref) & set(cmd))
    if len(stamps) < 2:
        raise ConfigError(f"{path}: fewer than two samples with odometry, reference and command")
    q_true = np.array([M.generalized_from_msg(truth[s])[0] for s in stamps])
    out = {"t": np.array(stamps) * 1e-9, "q_true": q_true, "position": q_true[:, :3],
           "reference": np.array([M.reference_from_msg(ref[s]).position for s in stamps]),
           "u1": np.array([cmd[s].wrench.force.z for s in stamps]),
           "cmd": np.array([M.wrench_from_msg(cmd[s]) for s in stamps])}
    for key, topic in (("estimate", f"{ns}/disturbance"), ("true_disturbance", f"{ns}/ground_truth/disturbance")):
        msgs = {M.to_ns(m.header.stamp): m for _, m in data.get(topic, [])}
        out[key] = (np.array([M.accel_from_msg(msgs[s]) for s in stamps])
                    if msgs and all(s in msgs for s in stamps) else None)
    out["odom_count"] = len(data.get(f"{ns}/odom", []))
    out["truncated"] = bool(truncated)
    return out


def score_series(s: dict, path="") -> dict:
    """ISE, ISCI of bag_series output."""
    return {"bag": str(path), "ise": metrics.ise(s["t"], s["position"], s["reference"]),
            "isci": metrics.isci(s["t"], s["u1"]), "samples": len(s["t"]),
            "t_end": float(s["t"][-1]), "truncated": s.get("truncated", False)}


def score_bag(path, namespace: str = "") -> dict:
    return score_series(bag_series(path, namespace), path)
