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
"""`rmfc table`'s output: every flight, every cell's statistics beside the paper's Table 3
(table.json, table.md), box plots per scenario and the noise curve (plots/).

table.json: {"meta", "cells", "runs"}. A cell (scenario, controller, profile) carries
flights, diverged, ise_/isci_ median, q1, q3, p_vs_rmfc (rmfc_ros.experiments.stats), the
paper's values where Table 3 has them and ise_ratio = median / paper. A run is one
flight's row (row()): its draws, ise, isci, diverged and, through ROS, its bag.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from rmfc_ros.core.control.factory import controllers
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE
from rmfc_ros.experiments.paper import paper_value, papers_flight
from rmfc_ros.experiments.runs import CURVE
from rmfc_ros.experiments.stats import cells, lost, summarize

KEYS = ("scenario", "controller", "profile")


def label(controller: str) -> str:
    """A controller's name in tables and plots (its registry spec's label)."""
    spec = controllers().get(controller)
    return spec.label if spec else controller


def _papers(r: dict) -> bool:
    """Does Table 3 have this flight's cell? (the whole square, the AR.Drone, no noise curve)"""
    return r["profile"] != CURVE and papers_flight(r.get("vehicle", DEFAULT_VEHICLE),
                                                   r.get("trajectory", DEFAULT_TRAJECTORY), r.get("seconds"))


def table_cells(runs: list[dict]) -> list[dict]:
    """The statistics of every (scenario, controller, profile) but the noise curve's,
    with the paper's values and the ratio of the median ISE to them."""
    lines = summarize([r for r in runs if r["profile"] != CURVE], KEYS)
    first = {k: rs[0] for k, rs in cells(runs, KEYS).items()}
    for c in lines:
        p_ise, p_isci = paper_value(c["scenario"], c["controller"]) if _papers(first[tuple(c[k] for k in KEYS)]) \
            else (None, None)
        c.update(paper_ise=p_ise, paper_isci=p_isci,
                 ise_ratio=c["ise_median"] / p_ise if p_ise and np.isfinite(c["ise_median"]) else None)
    return lines


def curve_cells(runs: list[dict]) -> list[dict]:
    """The noise curve's statistics per (controller, Nc)."""
    return summarize([r for r in runs if r["profile"] == CURVE], ("controller", "noise_amplitude"))


def _g(v, nd=3) -> str:
    if v is not None and v == np.inf:
        return "∞"
    if v is None or not np.isfinite(v):
        return "—"
    return f"{v:.{nd}g}" if abs(v) < 1e3 else f"{v:.0f}"


def _cell(c: dict) -> str:
    """'median (q1-q3)' over every flight, a lost one ranked +inf (stats.lost), with 'k/N
    lost' when any was, 'lost (k/N)' when more than half were; the infrastructure failures
    left out."""
    left = c.get("infrastructure_failures", 0)
    n, k = c["flights"], c["diverged"]
    s = "no flight" if not n else f"lost ({k}/{n})" if 2 * k > n else \
        f"{_g(c['ise_median'])} ({_g(c['ise_q1'])}-{_g(c['ise_q3'])})" + (f", {k}/{n} lost" if k else "")
    return s + (f", {left} left out (infrastructure)" if left else "")


def _p(c: dict) -> str:
    """'raw (Holm)' p against R-MFC, '—' without a test."""
    return "—" if c["p_vs_rmfc"] is None else f"{c['p_vs_rmfc']:.2g} ({c['p_holm']:.2g})"


def markdown(lines: list[dict], curve: list[dict], runs: list[dict], title: str, ros: list[dict] = ()) -> str:
    """table.md: the cells per profile, the profiles side by side, the noise curve, the
    flights through ROS and R-MFC's estimate error."""
    n = max((c["flights"] for c in lines), default=0)
    out = [f"# {title}", "",
           f"Each cell: median ISE [m² s] (interquartile range) of {n} paired flights, every flight counted: a "
           "lost one (ended early, or RMS position error above 1 m) ranks +inf, and a cell more than half lost "
           "reads 'lost'; p: two-sided Wilcoxon signed-rank test against R-MFC on the same flights (a lost flight "
           "ranks worst), raw and, in brackets, Holm-Bonferroni adjusted across the table's tests; ratio: "
           "median / paper.", ""]
    out += _through_ros(ros)
    for profile in dict.fromkeys(c["profile"] for c in lines):
        out += [f"## Profile: {profile}", "",
                "| scenario | controller | ISE median (IQR) | p vs R-MFC (Holm) | ISE (paper) | ratio "
                "| ISCI median | ISCI (paper) |", "|---|---|---|---|---|---|---|---|"]
        for c in (c for c in lines if c["profile"] == profile):
            out.append(f"| {c['scenario']} | {label(c['controller'])} | {_cell(c)} | {_p(c)} | {_g(c['paper_ise'])} | "
                       f"{_g(c['ise_ratio'])} | {_g(c['isci_median'], 5)} | {_g(c['paper_isci'], 5)} |")
        out.append("")
    profiles = list(dict.fromkeys(c["profile"] for c in lines))
    if len(profiles) > 1:
        by = {(c["scenario"], c["controller"], c["profile"]): c for c in lines}
        out += ["## Profiles side by side (median ISE [m² s]; which one has the paper's magnitude?)", "",
                "| scenario | controller | " + " | ".join(profiles) + " | paper |",
                "|---|---|" + "---|" * (len(profiles) + 1)]
        for s, c in dict.fromkeys((c["scenario"], c["controller"]) for c in lines):
            cs = [by.get((s, c, p)) for p in profiles]
            out.append(f"| {s} | {label(c)} | " + " | ".join(_cell(x) if x else "—" for x in cs)
                       + f" | {_g(cs[0]['paper_ise'])} |")
        out.append("")
    if curve:
        levels = sorted({c["noise_amplitude"] for c in curve})
        by = {(c["controller"], c["noise_amplitude"]): c for c in curve}
        out += ["## Noise curve (basic scenario, median ISE [m² s] against eq. 37's Nc)", "",
                "| controller | " + " | ".join(f"Nc = {x:g}" for x in levels) + " |",
                "|---|" + "---|" * len(levels)]
        for law in dict.fromkeys(c["controller"] for c in curve):
            out.append(f"| {label(law)} | " + " | ".join(_cell(by[(law, x)]) if (law, x) in by else "—"
                                                         for x in levels) + " |")
        out.append("")
    with_estimate = runs if any(r.get("delta_f_rms") for r in runs) else list(ros)
    est = cells([r for r in with_estimate if r["controller"] == "rmfc" and r["profile"] == "full"
                 and r.get("delta_f_rms")], ("scenario",))
    if est:
        out += ["R-MFC's estimate dF^ against the disturbance the plant applied (median over the flights of "
                "the RMS error; position rows [m/s²], attitude rows [rad/s²]; the estimate lags by the "
                "differentiator's delay, not compensated):", "",
                "| scenario | x | y | z | phi | theta | psi |", "|---|---|---|---|---|---|---|"]
        for (s,), rs in est.items():
            med = np.median([r["delta_f_rms"] for r in rs], axis=0)
            out.append(f"| {s} | " + " | ".join(f"{v:.4f}" for v in med) + " |")
    return "\n".join(out) + "\n"


def _through_ros(ros: list[dict]) -> list[str]:
    """The lines on the flights through ROS: retries, and agreement with their headless twins."""
    if not ros:
        return []
    retried, lost = sum(r.get("retries", 0) for r in ros), sum(bool(r.get("infrastructure")) for r in ros)
    out = [f"Through ROS: {len(ros)} flights through the nodes, each scored from its bag. Infrastructure: "
           f"{retried} flights flown again after the stack failed them (a node lost, a disk error), {lost} left "
           "out when every retry failed too; never counted against a law."]
    compared = [r for r in ros if "equal_to_headless" in r]
    if compared:
        differ = [r for r in compared if not r["equal_to_headless"]]
        both = sum(r["equal_to_headless"] and r["diverged"] for r in compared)
        out[-1] += (f" {len(compared) - len(differ)} of {len(compared)} agree with their headless twins (the "
                    f"statistics' flights): the same ISE to 1e-9, or diverged on both routes ({both}; the ISE of "
                    "a diverged flight stops at the 50 m rule headless, at the first gate or failsafe through "
                    "ROS)" + (". These differ:" if differ else "."))
        out += ["", "| flight | ISE through ROS | ISE headless |", "|---|---|---|"] if differ else []
        out += [f"| {r['name']} | {_g(r['ise'], 6)}{' (diverged)' if r['diverged'] else ''} | "
                f"{_g(r['headless_ise'], 6)}{' (diverged)' if r['headless_diverged'] else ''} |" for r in differ]
    return out + [""]


def box_plots(runs: list[dict], out: Path) -> list[Path]:
    """plots/box_<profile>.png: per scenario a panel, per controller a box of the ISEs
    of its flights that were not lost (stats.lost; their count in the tick label). A panel
    whose flights were all lost has no box and says so (a log axis needs a value)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    written = []
    for profile in dict.fromkeys(r["profile"] for r in runs if r["profile"] != CURVE):
        rows = [r for r in runs if r["profile"] == profile]
        scen = list(dict.fromkeys(r["scenario"] for r in rows))
        laws = list(dict.fromkeys(r["controller"] for r in rows))
        fig, axes = plt.subplots(1, len(scen), figsize=(2.6 * len(scen) + 1, 4), squeeze=False)
        for ax, s in zip(axes[0], scen):
            data, ticks = [], []
            for c in laws:
                rs = [r for r in rows if r["scenario"] == s and r["controller"] == c]
                ok = [r["ise"] for r in rs if not lost(r)]
                data.append(ok or [np.nan])
                ticks.append(label(c) + (f"\n{len(rs) - len(ok)} lost" if len(ok) < len(rs) else ""))
            ax.boxplot(data)
            ax.set_xticks(range(1, len(laws) + 1), ticks, rotation=60, fontsize=7)
            if np.isfinite(np.concatenate(data)).any():
                ax.set_yscale("log")
            else:
                ax.text(0.5, 0.5, "every flight lost", transform=ax.transAxes, ha="center", fontsize=8)
            ax.set_title(s, fontsize=9)
            ax.grid(alpha=0.3, axis="y")
        axes[0][0].set_ylabel("ISE [m² s]")
        fig.suptitle(f"ISE per flight, profile {profile!r}")
        fig.tight_layout()
        path = out / f"box_{profile.replace(' ', '_')}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def noise_curve_plot(curve: list[dict], path: Path) -> Path | None:
    """ISE median and IQR against Nc per controller; the curve ends where most flights
    of a level were lost (a cross there)."""
    if not curve:
        return None
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for i, law in enumerate(dict.fromkeys(c["controller"] for c in curve)):
        cs = sorted((c for c in curve if c["controller"] == law), key=lambda c: c["noise_amplitude"])
        flown = [c for c in cs if c["failure_rate"] <= 0.5]
        x = [c["noise_amplitude"] for c in flown]
        line, = ax.plot(x, [c["ise_median"] for c in flown], marker="o", ms=3, color=f"C{i % 10}", label=label(law))
        ax.fill_between(x, [c["ise_q1"] for c in flown], [c["ise_q3"] if np.isfinite(c["ise_q3"]) else np.nan
                                                          for c in flown], color=line.get_color(), alpha=0.15)
        gone = [c for c in cs if c["failure_rate"] > 0.5]
        if gone:
            ax.plot([gone[0]["noise_amplitude"]], [flown[-1]["ise_median"] if flown else 1.0], "x",
                    color=line.get_color(), ms=8)
    ax.set_yscale("log")
    ax.set_xlabel("noise amplitude Nc [m, rad] (eq. 37; the paper's is 0.02)")
    ax.set_ylabel("ISE [m² s], median and IQR")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _finite(x):
    """x with every NaN or infinity as None: table.json is strict JSON."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x


def write_json(out: Path, runs: list[dict], meta: dict, ros: list[dict] = ()) -> dict:
    """table.json: meta, cells, noise curve, every flight of the statistics, and the flights
    through ROS (ros_runs; in the protocol route each with its headless twin's ISE)."""
    out.mkdir(parents=True, exist_ok=True)
    lines, curve = table_cells(runs), curve_cells(runs)
    doc = {"meta": meta, "cells": lines, "noise_curve": curve, "runs": runs, "ros_runs": list(ros)}
    tmp = out / "table.json.tmp"      # a reader never sees half a file
    tmp.write_text(json.dumps(_finite(doc), indent=1, allow_nan=False))
    tmp.replace(out / "table.json")
    return {"cells": lines, "noise_curve": curve}


def write(out: Path, runs: list[dict], title: str, meta: dict, ros: list[dict] = ()) -> dict:
    """table.json, table.md and the box and noise-curve plots in out; returns the cells."""
    written = write_json(out, runs, meta, ros)
    (out / "table.md").write_text(markdown(written["cells"], written["noise_curve"], runs, title, ros))
    (out / "plots").mkdir(exist_ok=True)
    box_plots(runs, out / "plots")
    noise_curve_plot(written["noise_curve"], out / "plots" / "noise_curve.png")
    return written
