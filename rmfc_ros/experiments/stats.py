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
[m^2 s, N^2 s] and `diverged`. cells() groups them; summarize() gives each cell the median
and interquartile range (25-75 %) of ISE and ISCI over the flights that did not diverge,
the number that did, and the two-sided Wilcoxon signed-rank p-value of its ISEs against
the reference law's on the same runs.

A flight with `infrastructure` set (the stack failed it after its retries: a node lost,
a disk error) is no result of its law: it is left out of the cell and out of every pair
it is in, and counted (`infrastructure_failures`); `retries` adds up the flights flown
again.
"""
from __future__ import annotations

import numpy as np
from scipy.stats import wilcoxon

REFERENCE = "rmfc"
# A diverged flight ranks above any flown one in the paired test (its ISE stops at 50 m
# of error, <= 1e5 m^2 s over 40 s); two diverged flights tie.
DIVERGED_RANK = 1e9


def cells(rows: list[dict], keys: tuple) -> dict:
    """tuple of the keys' values -> the cell's flights, in first-seen order."""
    out: dict = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in keys), []).append(r)
    return out


def quartiles(values) -> tuple:
    """(q1, median, q3) of a 1-D sample; NaNs for an empty one."""
    v = np.asarray(values, float)
    return tuple(float(x) for x in np.percentile(v, [25, 50, 75])) if v.size else (np.nan,) * 3


def paired_p(a: list[dict], b: list[dict]) -> float | None:
    """Two-sided Wilcoxon signed-rank p of two cells' ISEs paired by `run`; None when the
    runs do not pair or every pair is tied."""

    def ise(rs):
        return {r["run"]: DIVERGED_RANK if r["diverged"] or not np.isfinite(r["ise"]) else r["ise"] for r in rs}

    if {r["run"] for r in a} != {r["run"] for r in b}:
        return None
    x, y = ise(flown(a)), ise(flown(b))
    common = sorted(set(x) & set(y))
    if not common:
        return None
    xa, ya = np.array([x[k] for k in common]), np.array([y[k] for k in common])
    return float(wilcoxon(xa, ya).pvalue) if np.any(xa != ya) else None


def flown(rows: list[dict]) -> list[dict]:
    """The flights that are a law's result (no infrastructure failure)."""
    return [r for r in rows if not r.get("infrastructure")]


def summarize(rows: list[dict], keys: tuple, law: str = "controller") -> list[dict]:
    """One line per cell: its keys, flights (the law's results), diverged, failure_rate,
    infrastructure_failures, retries, ise_/isci_ median, q1, q3, and p_vs_rmfc (paired_p
    against the cell with `law` = REFERENCE and the same other keys; None for R-MFC itself
    or without such a cell)."""
    groups = cells(rows, keys)
    i = keys.index(law)
    res = []
    for key, every in groups.items():
        rs = flown(every)
        ok = [r for r in rs if not r["diverged"]]
        line = dict(zip(keys, key), flights=len(rs), diverged=len(rs) - len(ok),
                    failure_rate=1 - len(ok) / len(rs) if rs else np.nan,
                    infrastructure_failures=len(every) - len(rs), retries=sum(r.get("retries", 0) for r in every))
        for m in ("ise", "isci"):
            q1, med, q3 = quartiles([r[m] for r in ok])
            line.update({f"{m}_median": med, f"{m}_q1": q1, f"{m}_q3": q3})
        ref = key[:i] + (REFERENCE,) + key[i + 1:]
        line["p_vs_rmfc"] = paired_p(groups[ref], every) if key[i] != REFERENCE and ref in groups else None
        res.append(line)
    return res
