"""Every scenario x controller, written beside the paper's Table 3 (table.json, table.md)."""
from __future__ import annotations

import json
from pathlib import Path

from rmfc_ros.experiments.paper import paper_value

COLUMNS = ("scenario", "controller", "variant", "ise", "isci", "paper_ise", "paper_isci")


def label(controller: str) -> str:
    """A controller's name in tables and plots (its registry spec's label)."""
    from rmfc_ros.core.control.factory import controllers
    spec = controllers().get(controller)
    return spec.label if spec else controller


def row(scenario: str, controller: str, ise: float, isci: float, variant: str = "", **extra) -> dict:
    """One run's entry of table.json; ratios to the paper where it has the cell."""
    from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
    from rmfc_ros.core.vehicles import DEFAULT_VEHICLE
    papers = (not variant and extra.get("vehicle", DEFAULT_VEHICLE) == DEFAULT_VEHICLE
              and extra.get("trajectory", DEFAULT_TRAJECTORY) == DEFAULT_TRAJECTORY)
    p_ise, p_isci = paper_value(scenario, controller) if papers else (None, None)
    r = {"scenario": scenario, "controller": controller, "variant": variant,
         "ise": ise, "isci": isci, "paper_ise": p_ise, "paper_isci": p_isci,
         "ise_ratio": ise / p_ise if p_ise else None,
         "isci_ratio": isci / p_isci if p_isci else None}
    r.update(extra)
    return r


def _fmt(v, nd=4):
    return "—" if v is None else f"{v:.{nd}f}"


def markdown(rows: list[dict], title: str) -> str:
    lines = [f"# {title}", "",
             "| scenario | controller | ISE (ours) | ISE (paper) | ratio | ISCI (ours) | ISCI (paper) | ratio |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = label(r["controller"]) + (f" ({r['variant']})" if r["variant"] else "")
        ise = _fmt(r["ise"]) + (f" ± {r['ise_std']:.4f}" if r.get("ise_std") is not None else "")
        ise_ratio, isci_ratio = r["ise_ratio"], r["isci_ratio"]
        if r.get("diverged"):   # the numbers of a diverged run compare with nothing
            ise, ise_ratio, isci_ratio = f"diverged (t={r.get('t_end', 0):.1f} s)", None, None
        lines.append(f"| {r['scenario']} | {name} | {ise} | {_fmt(r['paper_ise'])} | "
                     f"{_fmt(ise_ratio, 2)} | {_fmt(r['isci'], 2)} | {_fmt(r['paper_isci'], 2)} | "
                     f"{_fmt(isci_ratio, 3)} |")
    est = [r for r in rows if r.get("delta_f_rms") and r["controller"] == "rmfc" and not r["variant"]]
    if est:
        lines += ["", "R-MFC estimate dF^ against the disturbance the plant applied (RMS error, "
                  "position rows [m/s^2], attitude rows [rad/s^2]; the estimate lags by the "
                  "differentiator's delay, not compensated):", "",
                  "| scenario | x | y | z | phi | theta | psi |", "|---|---|---|---|---|---|---|"]
        for r in est:
            lines.append(f"| {r['scenario']} | " + " | ".join(f"{v:.4f}" for v in r["delta_f_rms"]) + " |")
    return "\n".join(lines) + "\n"


def write(out: Path, rows: list[dict], title: str, meta: dict) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.json").write_text(json.dumps({"meta": meta, "runs": rows}, indent=2))
    (out / "table.md").write_text(markdown(rows, title))
