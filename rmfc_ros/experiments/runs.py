"""The paper's experiment as a list of runs: every scenario x controller, the noise
scenario over several seeds, and the labelled extra variants of R-MFC (READING.md):
"feedforward off" (eq. 31 as printed) and the "literal" eq. 8 estimator."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rmfc_ros.core.control.base import RMFCGains
from rmfc_ros.core.control.factory import ControlOptions, load_gains
from rmfc_ros.core.model import NominalModel

TABLE_SCENARIOS = ("basic", "uncertainty", "payload", "noise", "wind", "payload100")
CONTROLLERS = ("bs", "mfc", "rmfc")
LITERAL_KAPPA_FACTOR = 3.0   # kappa = 3 Bc: the literal mode's stable range for N = 11


@dataclass
class RunSpec:
    """One run: a scenario, a controller's options and gains, a noise seed and a label."""

    scenario: str
    controller: str
    variant: str = ""
    seed: int | None = None
    options: dict = field(default_factory=dict)
    gains: object = None

    def control_options(self) -> ControlOptions:
        return ControlOptions(controller=self.controller, **self.options)

    def name(self) -> str:
        v = f"-{self.variant.replace(' ', '_')}" if self.variant else ""
        s = f"-seed{self.seed}" if self.seed is not None else ""
        return f"{self.scenario}-{self.controller}{v}{s}"


def variants() -> list[tuple[str, dict, object]]:
    """(label, control options, gains) of the extra R-MFC rows."""
    kappa = tuple(LITERAL_KAPPA_FACTOR * NominalModel().input_gain)
    base = load_gains("rmfc")
    literal_gains = RMFCGains(K_ES=tuple(base.K_ES), K_DI=tuple(base.K_DI), kappa=kappa)
    return [("feedforward off", {"feedforward": False}, None),
            ("literal eq8 k=3B", {"estimator_mode": "literal", "window_position": 11,
                                  "window_attitude": 11}, literal_gains)]


def table_runs(scenarios=TABLE_SCENARIOS, controllers=CONTROLLERS, noise_seeds: int = 5,
               with_variants: bool = True) -> list[RunSpec]:
    runs = []
    for s in scenarios:
        seeds = list(range(1, noise_seeds + 1)) if s == "noise" else [None]
        for seed in seeds:
            for c in controllers:
                runs.append(RunSpec(s, c, seed=seed))
            if with_variants and "rmfc" in controllers:
                for label, opts, gains in variants():
                    runs.append(RunSpec(s, "rmfc", label, seed, opts, gains))
    return runs


def aggregate(results: list[dict]) -> list[dict]:
    """Merge runs that differ only by seed into mean +- std rows (ise_std, isci_std)."""
    groups: dict[tuple, list[dict]] = {}
    for r in results:
        groups.setdefault((r["scenario"], r["controller"], r["variant"]), []).append(r)
    rows = []
    for members in groups.values():
        r = dict(members[0])
        if len(members) > 1:
            for k in ("ise", "isci"):
                vals = np.array([m[k] for m in members])
                r[k], r[f"{k}_std"] = float(vals.mean()), float(vals.std(ddof=1))
            r["seeds"] = [m.get("seed") for m in members]
            r["runs"] = members
            r["diverged"] = any(m.get("diverged") for m in members)
            for k in ("ise", "isci"):
                p = r.get(f"paper_{k}")
                r[f"{k}_ratio"] = r[k] / p if p else None
        rows.append(r)
    return rows
