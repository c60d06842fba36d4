"""The paper's experiment as a list of runs: every scenario x controller, the noise
scenario over several seeds, and the labelled extra variants of R-MFC (READING.md):
"feedforward off" (eq. 31 as printed) and the "literal" eq. 8 estimator."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rmfc_ros.core.control.factory import ControlOptions, load_gains
from rmfc_ros.core.control.factory import controllers as controllers_registered
from rmfc_ros.core.control.laws.rmfc import RMFCGains
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, load_vehicle
from rmfc_ros.experiments.paper import PAPER_SCENARIOS

TABLE_SCENARIOS = PAPER_SCENARIOS + ("payload100",)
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
    vehicle: str = DEFAULT_VEHICLE
    trajectory: str = DEFAULT_TRAJECTORY

    def control_options(self) -> ControlOptions:
        return ControlOptions(controller=self.controller, **self.options)

    def name(self) -> str:
        v = f"-{self.variant.replace(' ', '_')}" if self.variant else ""
        s = f"-seed{self.seed}" if self.seed is not None else ""
        where = "".join(f"-{Path(x).stem}" for x, d in ((self.vehicle, DEFAULT_VEHICLE),
                                                       (self.trajectory, DEFAULT_TRAJECTORY)) if x != d)
        return f"{self.scenario}-{self.controller}{v}{s}{where}"


def variants() -> list[tuple[str, dict, object]]:
    """(label, control options, gains) of the extra R-MFC rows."""
    kappa = tuple(LITERAL_KAPPA_FACTOR * NominalModel(load_vehicle().model_params()).input_gain)
    base = load_gains("rmfc")
    literal_gains = RMFCGains(K_ES=tuple(base.K_ES), K_DI=tuple(base.K_DI), kappa=kappa)
    return [("feedforward off", {"feedforward": False}, None),
            ("literal eq8 k=3B", {"estimator_mode": "literal", "window_position": 11,
                                  "window_attitude": 11}, literal_gains)]


def table_runs(scenarios=TABLE_SCENARIOS, controllers=None, noise_seeds: int = 5,
               with_variants: bool = True, vehicle: str = DEFAULT_VEHICLE,
               trajectory: str = DEFAULT_TRAJECTORY) -> list[RunSpec]:
    """Every scenario x controller (default: every registered one), the noise scenario
    over seeds 1..noise_seeds, and R-MFC's labelled variants."""
    controllers = list(controllers or controllers_registered())
    runs = []
    for s in scenarios:
        seeds = list(range(1, noise_seeds + 1)) if s == "noise" else [None]
        for seed in seeds:
            for c in controllers:
                runs.append(RunSpec(s, c, seed=seed, vehicle=vehicle, trajectory=trajectory))
            if with_variants and "rmfc" in controllers:
                for label, opts, gains in variants():
                    runs.append(RunSpec(s, "rmfc", label, seed, opts, gains, vehicle, trajectory))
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


def estimate_rms_error(estimate, true) -> list[float] | None:
    """RMS of (estimate - true disturbance), (n, 6) each, per generalized coordinate (the
    estimate lags by the estimator's delay; not compensated). None without an estimate."""
    if estimate is None or true is None or not np.any(estimate):
        return None
    return [float(v) for v in np.sqrt(np.mean((estimate - true) ** 2, axis=0))]


def fly_headless(spec: RunSpec) -> dict:
    """Fly one RunSpec headless and return its table row."""
    from rmfc_ros.core.scenario import load_scenario
    from rmfc_ros.core.trajectories import load_trajectory
    from rmfc_ros.experiments.closed_loop import simulate
    from rmfc_ros.experiments.table import row
    scenario = load_scenario(spec.scenario)
    if spec.seed is not None:
        scenario = scenario.with_seed(spec.seed)
    log = simulate(scenario, spec.control_options(), spec.gains, vehicle=load_vehicle(spec.vehicle),
                   trajectory=load_trajectory(spec.trajectory))
    return row(spec.scenario, spec.controller, log.ise(), log.isci(), spec.variant,
               seed=spec.seed, diverged=log.diverged, t_end=float(log.t[-1]),
               vehicle=spec.vehicle, trajectory=spec.trajectory,
               delta_f_rms=estimate_rms_error(log.estimate, log.true_disturbance))


def fly_ros(job) -> dict:
    """Fly (RunSpec, out dir) through the ROS stack into DIR/<name>, score it from the bag."""
    import yaml

    from rmfc_ros.core.control.base import gains_to_dict
    from rmfc_ros.experiments.score import bag_series, score_series
    from rmfc_ros.experiments.table import row
    from rmfc_ros.ros.stack import run_stack
    spec, out = job
    bag = out / spec.name()
    gains_file = ""
    if spec.gains is not None:
        gains_file = str(out / "gains" / f"{spec.name()}.yaml")
        Path(gains_file).parent.mkdir(parents=True, exist_ok=True)
        Path(gains_file).write_text(yaml.safe_dump({spec.controller: gains_to_dict(spec.gains)}))
    info = run_stack(bag, spec.scenario, spec.controller, spec.options, gains_file,
                     noise_seed=-1 if spec.seed is None else spec.seed,
                     vehicle=spec.vehicle, trajectory=spec.trajectory)
    series = bag_series(bag)
    s = score_series(series, bag)   # what `rmfc score` computes, from one read of the bag
    return row(spec.scenario, spec.controller, s["ise"], s["isci"], spec.variant, seed=spec.seed,
               bag=str(bag), diverged=not info["done"], t_end=s["t_end"],
               deadline_misses=info["deadline_misses"], vehicle=spec.vehicle, trajectory=spec.trajectory,
               delta_f_rms=estimate_rms_error(series["estimate"], series["true_disturbance"]))
