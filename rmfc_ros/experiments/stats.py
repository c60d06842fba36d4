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
"""Statistics of repeated flights, shared by `rmfc table` and `rmfc sweep`.

A flight is a dict with the keys that name its cell (e.g. controller, scenario), `run`
(its index: run i of every controller of a cell group flew the same draws), `ise`, `isci`
[m^2 s, N^2 s], `seconds` (the flight's planned length [s]) and `diverged` (it ended
before its time: the plant's vehicle failure). cells() groups them; summarize() gives each
cell the median and interquartile range (25-75 %) of ISE and ISCI over all its flights,
the number lost, and the two-sided Wilcoxon signed-rank p-value of its ISEs against the
reference law's on the same runs, raw and Holm-Bonferroni adjusted across every test of
the summary.

Every flight counts (README "Results"):
- a flight is *lost* (lost()) when it ended before its time (50 m of error headless, the
  nodes' gates or abort distance, a realtime failsafe), when its ISE is not a number, or
  when its RMS position error sqrt(ISE / seconds) exceeds LOST_RMS_M: a vehicle 1 m off
  its reference on average has not tracked the paper's 2 m steps, however long it flew;
- a lost flight's ISE and ISCI rank as +inf: it is in its cell's median and IQR (the
  median is inf when more than half were lost, and the cell then reads "lost"), and it
  ranks worst in the paired test, two lost flights tying.

A flight with `infrastructure` set (the stack failed it after its retries: a node lost,
a disk error) is no result of its law: it is left out of the cell and out of every pair
it is in, and counted (`infrastructure_failures`); `retries` adds up the flights flown
again.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.stats import wilcoxon

from rmfc_ros.core.metrics import LOST_RMS_M, rms_error

REFERENCE = "rmfc"


def lost(r: dict) -> bool:
    """Whether this flight counts as lost, by the module docstring's rule; r needs diverged,
    ise and seconds [s]."""
    ise = r["ise"]
    if r["diverged"] or ise is None or not math.isfinite(ise):
        return True
    return rms_error(ise, r["seconds"]) > LOST_RMS_M


def ranked(r: dict, metric: str) -> float:
    """The flight's ISE or ISCI as the statistics rank it: +inf for a lost flight."""
    return math.inf if lost(r) else float(r[metric])


def cells(rows: list[dict], keys: tuple) -> dict:
    """tuple of the keys' values -> the cell's flights, in first-seen order."""
    out: dict = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in keys), []).append(r)
    return out


def quartiles(values) -> tuple:
    """(q1, median, q3) of a 1-D sample that may hold +inf: numpy's default (linear
    interpolation between order statistics), where a quantile that needs an inf order
    statistic is inf; NaNs for an empty sample."""
    v = np.sort(np.asarray(values, float))
    if not v.size:
        return (math.nan,) * 3
    out = []
    for q in (0.25, 0.5, 0.75):
        pos = q * (v.size - 1)
        lo, hi = math.floor(pos), math.ceil(pos)
        if math.isinf(v[lo]) or math.isinf(v[hi]):
            out.append(math.inf)
        else:
            out.append(float(v[lo] + (v[hi] - v[lo]) * (pos - lo)))
    return tuple(out)


def holm(pvalues: list) -> list:
    """Holm-Bonferroni adjusted p-values, in the order given: the k-th smallest of m is
    multiplied by m - k + 1, capped at 1 and made monotone. None (no test) stays None and is
    not counted in the family."""
    idx = sorted((i for i, p in enumerate(pvalues) if p is not None), key=lambda i: pvalues[i])
    out, running = list(pvalues), 0.0
    for rank, i in enumerate(idx):
        running = max(running, min(1.0, (len(idx) - rank) * pvalues[i]))
        out[i] = running
    return out


def paired_p(a: list[dict], b: list[dict]) -> float | None:
    """Two-sided Wilcoxon signed-rank p of two cells' ISEs paired by `run`, a lost flight
    ranked worst (two lost flights tie); None when the runs do not pair or every pair is
    tied."""
    if {r["run"] for r in a} != {r["run"] for r in b}:
        return None
    x = {r["run"]: ranked(r, "ise") for r in flown(a)}
    y = {r["run"]: ranked(r, "ise") for r in flown(b)}
    common = sorted(set(x) & set(y))
    if not common:
        return None
    xa, ya = np.array([x[k] for k in common]), np.array([y[k] for k in common])
    # the test ranks differences: a lost flight becomes a value above every flown one, so
    # its difference to a flown flight outranks any difference between two flown ones
    finite = np.concatenate((xa[np.isfinite(xa)], ya[np.isfinite(ya)]))
    worst = 1e3 * max(1.0, float(np.max(np.abs(finite), initial=0.0)))
    xa, ya = np.where(np.isinf(xa), worst, xa), np.where(np.isinf(ya), worst, ya)
    return float(wilcoxon(xa, ya).pvalue) if np.any(xa != ya) else None


def flown(rows: list[dict]) -> list[dict]:
    """The flights that are a law's result (no infrastructure failure)."""
    return [r for r in rows if not r.get("infrastructure")]


def summarize(rows: list[dict], keys: tuple, law: str = "controller") -> list[dict]:
    """One line per cell: its keys, flights (the law's results), diverged (how many of them
    were lost, lost()), failure_rate, infrastructure_failures, retries, ise_/isci_ median,
    q1, q3 (a lost flight +inf), p_vs_rmfc (paired_p against the cell with `law` =
    REFERENCE and the same other keys; None for R-MFC itself or without such a cell) and
    p_holm (p_vs_rmfc adjusted across every line's test, holm())."""
    groups = cells(rows, keys)
    i = keys.index(law)
    res = []
    for key, every in groups.items():
        rs = flown(every)
        n_lost = sum(lost(r) for r in rs)
        line = dict(zip(keys, key), flights=len(rs), diverged=n_lost,
                    failure_rate=n_lost / len(rs) if rs else np.nan,
                    infrastructure_failures=len(every) - len(rs), retries=sum(r.get("retries", 0) for r in every))
        for m in ("ise", "isci"):
            q1, med, q3 = quartiles([ranked(r, m) for r in rs])
            line.update({f"{m}_median": med, f"{m}_q1": q1, f"{m}_q3": q3})
        ref = key[:i] + (REFERENCE,) + key[i + 1:]
        line["p_vs_rmfc"] = paired_p(groups[ref], every) if key[i] != REFERENCE and ref in groups else None
        res.append(line)
    for line, adjusted in zip(res, holm([line["p_vs_rmfc"] for line in res])):
        line["p_holm"] = adjusted
    return res
