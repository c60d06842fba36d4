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
"""Monte Carlo sweeps on the batched core, chunks as Dask tasks (`rmfc sweep`).

A spec (YAML) names the cells -- controllers x scenarios x trajectories x vehicles --,
`runs` flights per cell, a `seed`, and distributions of the flights' parameters:

    controllers: [rmfc, bs]
    scenarios: [payload]
    runs: 40
    seed: 7
    distributions:
      mass_factor: {uniform: [1.2, 1.8]}     # or {normal: [mean, std]}

Parameters (each optional): mass_factor (x the scenario's flying mass), inertia_factor
(x the vehicle's true inertia; the controller keeps the vehicle file's: a model error),
noise_amplitude (eq. 37's Nc [m, rad]; adds noise if the scenario has none),
wind_amplitude (x the eq. 38 gust's amplitudes; needs `wind`), wind_phase (+ the gust's
t_ref [s]; needs `wind`), turbulence_intensity (Dryden W20 [m/s]; adds turbulence).
Every flight has its own noise seed. Draws are made up front from
default_rng([seed, k]), k the index of the cell's (scenario, trajectory, vehicle), so a
flight's parameters do not depend on the chunking, and run i of every controller of a
scenario flies the same draws: summary.csv's `wilcoxon_p_vs_rmfc` is the two-sided
Wilcoxon signed-rank test of the ISEs of each law against R-MFC's, paired by run (a
lost flight, rmfc_ros.experiments.stats, counts as worse than every other), and
`wilcoxon_p_holm` the same Holm-Bonferroni adjusted across the sweep's tests.

Output in DIR: chunks/<cell>-<k>.parquet (written once, atomically: a killed sweep
resumes from them), flights.parquet (one row per flight: the cell, the run, every drawn
parameter, ise, isci, fitness, diverged, t_divergence), summary.csv (median, IQR and
failure rate per cell, lost flights +inf), ecdf_ise.png, box_ise.png, and ise_vs_<parameter>.png for every
drawn parameter (binned medians: with noise_amplitude drawn, the noise-robustness
curve). `gains: DIR` flies every law with DIR/<controller>.yaml. A chunk flown again
(its worker lost, or an error) is named in the log and counted (`retried`); its rows are
its last attempt's, the same as a first one's (a chunk's rows depend on it alone).
"""
from __future__ import annotations

import csv
import itertools
import json
import logging
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rmfc_ros.core.control.factory import controller_spec, load_gains
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.paths import read_mapping
from rmfc_ros.core.scenario import DRAWN as PARAMETERS
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories import load_trajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.experiments.batch import fly_batch
from rmfc_ros.experiments.stats import lost, ranked, summarize

# Attempts of a chunk after an error in it (a worker's death is Dask's own count:
# distributed.scheduler.allowed-failures, 3); every attempt is said in the log, and a
# chunk that failed them all is missing (assemble: run the sweep again), never a result
RETRIES = 2
log = logging.getLogger("rmfc_ros.sweep")

KEYS = ("controllers", "scenarios", "trajectories", "vehicles", "runs", "seed", "duration", "chunk",
        "distributions", "gains")
DEFAULT_CHUNK = 250


@dataclass
class SweepSpec:
    controllers: list
    scenarios: list
    trajectories: list = field(default_factory=lambda: ["square"])
    vehicles: list = field(default_factory=lambda: ["ardrone"])
    runs: int = 10
    seed: int = 0
    duration: float | None = None
    chunk: int = DEFAULT_CHUNK
    distributions: dict = field(default_factory=dict)
    gains: str | None = None      # a directory of <controller>.yaml gains files; None: Flight.gains_path

    def cells(self) -> list[tuple]:
        """(controller, scenario, trajectory, vehicle) of every cell, in spec order."""
        return list(itertools.product(self.controllers, self.scenarios, self.trajectories, self.vehicles))


def _names(spec: dict, key: str, check) -> list:
    v = spec.get(key)
    if v is None:
        return None
    v = [v] if isinstance(v, str) else v
    if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
        raise ConfigError(f"sweep spec: `{key}` must be a name or a list of names")
    for x in v:
        check(x)
    return v


def load_spec(path: str | Path) -> SweepSpec:
    """A validated SweepSpec from a YAML file; every mistake is one ConfigError line."""
    data = read_mapping(Path(path), "sweep spec")
    unknown = [k for k in data if k not in KEYS]
    if unknown:
        raise ConfigError(f"sweep spec: unknown key {unknown[0]!r}; expected one of {list(KEYS)}")
    for k in ("controllers", "scenarios"):
        if k not in data:
            raise ConfigError(f"sweep spec: `{k}` is required")
    kw = {"controllers": _names(data, "controllers", controller_spec),
          "scenarios": _names(data, "scenarios", load_scenario)}
    for k, check in (("trajectories", load_trajectory), ("vehicles", load_vehicle)):
        if k in data:
            kw[k] = _names(data, k, check)
    for k in ("runs", "seed", "chunk"):
        if k in data:
            v = data[k]
            if not isinstance(v, int) or isinstance(v, bool) or v < (0 if k == "seed" else 1):
                raise ConfigError(f"sweep spec: `{k}` must be an integer >= {0 if k == 'seed' else 1}, got {v!r}")
            kw[k] = v
    if "duration" in data:
        d = data["duration"]
        if not isinstance(d, (int, float)) or isinstance(d, bool) or not d > 0:
            raise ConfigError(f"sweep spec: `duration` must be a positive number of seconds, got {d!r}")
        kw["duration"] = float(d)
    dist = data.get("distributions") or {}
    if not isinstance(dist, dict):
        raise ConfigError("sweep spec: `distributions` must be a mapping")
    for name, d in dist.items():
        if name not in PARAMETERS:
            raise ConfigError(f"sweep spec: unknown parameter {name!r}; expected one of {list(PARAMETERS)}")
        if not (isinstance(d, dict) and len(d) == 1 and next(iter(d)) in ("uniform", "normal")):
            raise ConfigError(f"sweep spec: {name} must be {{uniform: [low, high]}} or {{normal: [mean, std]}}")
        kind, args = next(iter(d.items()))
        if not (isinstance(args, list) and len(args) == 2 and all(isinstance(a, (int, float)) for a in args)
                and all(np.isfinite(args))):
            raise ConfigError(f"sweep spec: {name}.{kind} must be two finite numbers")
        if kind == "uniform" and not args[0] <= args[1] or kind == "normal" and args[1] < 0:
            raise ConfigError(f"sweep spec: {name}.{kind} {args} is empty or has a negative spread")
    kw["distributions"] = dist
    if data.get("gains") is not None:
        g = Path(str(data["gains"]))
        g = g if g.is_absolute() or g.is_dir() else Path(path).parent / g
        for c in kw["controllers"]:
            load_gains(c, g / f"{c}.yaml")      # every file there and valid, or one line now
        kw["gains"] = str(g)
    spec = SweepSpec(**kw)
    for c in spec.cells():      # what a flight would refuse, refused now
        _check_cell(spec, c)
    return spec


def _check_cell(spec: SweepSpec, cell) -> None:
    sc = load_scenario(cell[1])
    for name in ("wind_amplitude", "wind_phase"):
        if name in spec.distributions and "wind" not in sc.disturbances:
            raise ConfigError(f"sweep spec: {name} needs a scenario with `wind`; {cell[1]} has none")


def flights_index(spec: SweepSpec, cell) -> int:
    """The index of a cell's flights: the same for every controller of a (scenario,
    trajectory, vehicle), so that the controllers fly the same draws (a paired design)."""
    others = list(itertools.product(spec.scenarios, spec.trajectories, spec.vehicles))
    return others.index(tuple(cell[1:]))


def draws(spec: SweepSpec, flights: int) -> dict:
    """name -> (runs,) values of the flights `flights` (flights_index), and `noise_seed`,
    from their own stream."""
    rng = np.random.default_rng([spec.seed, flights])
    out = {}
    for name in PARAMETERS:
        if name in spec.distributions:
            kind, (a, b) = next(iter(spec.distributions[name].items()))
            out[name] = rng.uniform(a, b, spec.runs) if kind == "uniform" else rng.normal(a, b, spec.runs)
    out["noise_seed"] = rng.integers(0, 2 ** 31 - 1, spec.runs)
    return out


def plan(spec: SweepSpec) -> list[dict]:
    """Every chunk of the sweep: cell, its index, first run, and its flights' draws."""
    chunks = []
    for ci, cell in enumerate(spec.cells()):
        d = draws(spec, flights_index(spec, cell))
        for k, start in enumerate(range(0, spec.runs, spec.chunk)):
            stop = min(start + spec.chunk, spec.runs)
            chunks.append({"name": f"{ci:04d}-{k:05d}", "cell": cell, "cell_index": ci, "start": start,
                           "draws": {n: v[start:stop].tolist() for n, v in d.items()},
                           "duration": spec.duration, "gains": spec.gains})
    return chunks


def run_chunk(chunk: dict) -> list[dict]:
    """The rows of one chunk: its flights in one batch (a Dask task; its rows depend on
    the chunk alone). With chunk["attempts"] (a file path), each attempt first appends a
    line to it, so the sweep can count the chunks flown again after a worker was lost."""
    if chunk.get("attempts"):
        with open(chunk["attempts"], "a") as f:
            f.write(f"{os.getpid()}\n")
    controller, scenario, trajectory, vehicle = chunk["cell"]
    gains_file = str(Path(chunk["gains"]) / f"{controller}.yaml") if chunk.get("gains") else ""
    gains = load_gains(controller, gains_file) if gains_file else None
    d = chunk["draws"]
    n = len(d["noise_seed"])
    params = [{k: d[k][i] for k in d} for i in range(n)]
    flights = [Flight(scenario=scenario, controller=controller, vehicle=vehicle, trajectory=trajectory,
                      duration=float(chunk["duration"] or 0.0), draws=p, gains_file=gains_file) for p in params]
    out = fly_batch(flights, [gains] * n)
    rows = []
    for i, p in enumerate(params):
        rows.append({"cell": chunk["cell_index"], "run": chunk["start"] + i, "controller": controller,
                     "scenario": scenario, "trajectory": trajectory, "vehicle": vehicle,
                     "seconds": flights[i].seconds, **{k: (int(p[k]) if k == "noise_seed" else float(p[k])) for k in p},
                     "ise": float(out.ise[i]), "isci": float(out.isci[i]), "fitness": float(out.fitness[i]),
                     "diverged": bool(out.diverged[i]),
                     "t_divergence": float(out.t_end[i]) if out.diverged[i] else float("nan")})
    return rows


def _write_chunk(path: Path, rows: list[dict]) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    tmp = path.with_suffix(".tmp")
    pq.write_table(pa.Table.from_pylist(rows), tmp)
    os.replace(tmp, path)       # a chunk is on disk whole or not at all


def _client(workers: int, scheduler: str | None):
    """(client, cluster or None): the given scheduler, else a LocalCluster on 127.0.0.1."""
    from distributed import Client, LocalCluster
    if scheduler:
        try:
            return Client(scheduler, timeout=20), None
        except (OSError, TimeoutError) as e:
            raise ConfigError(f"cannot reach the Dask scheduler {scheduler}: {e}") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address="127.0.0.1:0", silence_logs=40)
    return Client(cluster), cluster


def run_sweep(spec: SweepSpec, out: Path, workers: int = 2, scheduler: str | None = None,
              progress=None) -> dict:
    """Run every chunk not yet on disk under out/chunks, then write the table, summary and
    plots. Returns {"flights", "chunks", "redone", "skipped", "wall_s"}."""
    from distributed import as_completed
    out = Path(out)
    (out / "chunks").mkdir(parents=True, exist_ok=True)
    (out / "spec.json").write_text(json.dumps(spec.__dict__, indent=1, default=str))
    chunks = plan(spec)
    todo = [c for c in chunks if not (out / "chunks" / f"{c['name']}.parquet").exists()]
    t0 = time.perf_counter()
    retried = []
    if todo:
        marks = {c["name"]: out / "chunks" / f"{c['name']}.attempts" for c in todo}
        for m in marks.values():
            m.unlink(missing_ok=True)
        client, cluster = _client(workers, scheduler)
        try:
            futures = [client.submit(run_chunk, {**c, "attempts": str(marks[c["name"]])},
                                     key=f"rmfc-chunk-{c['name']}-{spec.seed}", pure=False, retries=RETRIES)
                       for c in todo]
            names = {f.key: c["name"] for f, c in zip(futures, todo)}
            done = as_completed(futures)
            futures.clear()
            for fut in done:
                name = names[fut.key]
                try:
                    _write_chunk(out / "chunks" / f"{name}.parquet", fut.result())
                except Exception as e:     # every retry failed: its flights are missing, never a law's result
                    log.error(f"chunk {name} failed after its retries ({type(e).__name__}: {e})")
                # on disk now: a worker lost later must not make the scheduler fly it again
                fut.release()
                if _attempts(marks[name]) > 1:
                    log.warning(f"chunk {name} was flown {_attempts(marks[name])} times (a worker lost or an "
                                "error); its rows are the last attempt's, the same as a first one's")
                if progress:
                    progress(1)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        retried = [c["name"] for c in todo if _attempts(marks[c["name"]]) > 1]
    table = assemble(out, chunks)
    summary(table, out)
    plots(table, out)
    return {"flights": len(table), "chunks": len(chunks), "run": len(todo), "skipped": len(chunks) - len(todo),
            "retried": retried, "wall_s": time.perf_counter() - t0}


def _attempts(mark: Path) -> int:
    """Attempts a chunk's marker file counts (0 where it is not readable here: the workers of
    a remote scheduler write it on their own disk)."""
    try:
        return len(mark.read_text().split())
    except OSError:
        return 0


def assemble(out: Path, chunks: list[dict]):
    """flights.parquet from the chunk files, in plan order; a missing chunk is an error."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    tables = []
    for c in chunks:
        p = out / "chunks" / f"{c['name']}.parquet"
        if not p.exists():
            raise ConfigError(f"chunk {p} is missing: run the sweep again to finish it")
        tables.append(pq.read_table(p))
    table = pa.concat_tables(tables, promote_options="default")
    pq.write_table(table, out / "flights.parquet")
    return table.to_pylist()


def summary(rows: list[dict], out: Path) -> list[dict]:
    """Median, IQR (25-75 %) of ISE and ISCI, the failure rate and the paired test against
    R-MFC per cell (rmfc_ros.experiments.stats) -> summary.csv."""
    res = summarize(rows, ("controller", "scenario", "trajectory", "vehicle"))
    for line in res:
        line["wilcoxon_p_vs_rmfc"] = line.pop("p_vs_rmfc")
        line["wilcoxon_p_holm"] = line.pop("p_holm")
    with open(out / "summary.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(res[0]))
        w.writeheader()
        w.writerows(res)
    return res


def plots(rows: list[dict], out: Path) -> None:
    """ECDF and box plots of ISE per cell (a lost flight, stats.lost, is off the scale: counted in
    the legend, the ECDF ending below 1), and ISE against each drawn parameter."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cells = {}
    for r in rows:
        cells.setdefault(f"{r['controller']} {r['scenario']} {r['trajectory']} {r['vehicle']}", []).append(r)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    laws = list(dict.fromkeys(r["controller"] for r in rows))
    others = list(dict.fromkeys(n.split(" ", 1)[1] for n in cells))
    styles = ("-", "--", ":", "-.")
    for name, rs in cells.items():
        v = np.sort([r["ise"] for r in rs if not lost(r)])
        law, rest = name.split(" ", 1)
        if len(v):   # colour: the law; line style: the rest of the cell
            ax.step(v, np.arange(1, len(v) + 1) / len(rs), where="post", color=f"C{laws.index(law) % 10}",
                    linestyle=styles[others.index(rest) % len(styles)],
                    label=f"{name} ({sum(lost(r) for r in rs)} lost)")
    ax.set_xscale("log")
    ax.set_xlabel("ISE [m² s]")
    ax.set_ylabel("fraction of flights")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "ecdf_ise.png", dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    names = list(cells)
    ax.boxplot([[r["ise"] for r in cells[n] if not lost(r)] or [np.nan] for n in names])
    ax.set_xticks(range(1, len(names) + 1), names, rotation=20, fontsize=7)
    ax.set_yscale("log")
    ax.set_ylabel("ISE [m² s]")
    fig.tight_layout()
    fig.savefig(out / "box_ise.png", dpi=120)
    plt.close(fig)
    for name in PARAMETERS:                  # ISE against each drawn parameter (a curve)
        if not rows or name not in rows[0]:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        for cell, rs in cells.items():
            x = np.array([r[name] for r in rs])
            y = np.array([ranked(r, "ise") for r in rs])      # a lost flight: +inf
            edges = np.quantile(x, np.linspace(0, 1, 9))
            mids, med, gone = [], [], []
            for lo, hi in zip(edges[:-1], edges[1:]):
                m = (x >= lo) & (x <= hi)
                if m.any():
                    mids.append(0.5 * (lo + hi))
                    med.append(float(np.median(y[m])) if np.isfinite(np.median(y[m])) else np.nan)
                    gone.append(np.isinf(y[m]).mean())
            law = cell.split(" ", 1)[0]
            line, = ax.plot(mids, med, marker="o", ms=3, label=cell, color=f"C{laws.index(law) % 10}",
                            linestyle=styles[others.index(cell.split(" ", 1)[1]) % len(styles)])
            for xm, g in zip(mids, gone):
                if g > 0.5:       # most of the bin was lost: the curve ends there
                    ax.axvline(xm, color=line.get_color(), alpha=0.3)
                    break
        ax.set_yscale("log")
        ax.set_xlabel(name)
        ax.set_ylabel("median ISE [m² s] (a line: most lost from here)")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / f"ise_vs_{name}.png", dpi=120)
        plt.close(fig)
