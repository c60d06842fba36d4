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
"""The paper's tuning protocol (section V): a genetic algorithm on the basic scenario,
headless, fitness eq. (35) -- the time-averaged squared position and attitude error --
gains then frozen for every scenario. deap supplies the operators.

Genome: the gains fields a law's spec lists as `tuned` (ControllerSpec.tuned), one gene per
entry (6 or 3), in that order; the other fields keep their defaults. Bounds, the same policy for
every law: each gene within BOUND_FACTOR of the field's default (Table 2 for R-MFC and
MFC, sqrt(K_ES - 1) for BS, 1 for MFC's alpha_scale) and, where the law's literature
publishes gains for the vehicle tuned (config/gains/published/<vehicle>/<law>.yaml, each
saying where they come from), within BOUND_FACTOR of those too: the bounds span both, and
the published genome is one of the first population, so the search starts from what the
literature flies. When the starting genome loses the vehicle (PENALTY: Table 2's gains on
a Crazyflie with a 72 ms motor lag), the last individuals of the first population are it
scaled as a whole by RESCUE, so the search does not start blind; a start that flies
leaves the first population as it was. Wider bounds let the noise-free basic fitness push the gains to
bandwidths that diverge under the noise scenario (measured: with K in [1, 80] all three
controllers diverged under noise) -- a choice (README). A run that diverges, leaves the
square or fails numerically scores PENALTY; a configuration error is raised.
"""
from __future__ import annotations

import multiprocessing as mp
import random
import shlex
import signal
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml
from deap import base, tools

from rmfc_ros.core.control.base import TABLE2_K_DI, TABLE2_K_ES, gains_to_dict
from rmfc_ros.core.control.factory import controller_spec, file_options, load_gains
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.scenario import DEFAULT_SCENARIO, load_scenario
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments.batch import batch_key, fly_batch
from rmfc_ros.experiments.closed_loop import fly

PENALTY = 1e3
BOUND_FACTOR = (0.5, 1.5)
# the starting genome's scales tried when it scores PENALTY (tune): the bounds' range
RESCUE = (0.5, 0.625, 0.75, 0.875, 1.25, 1.5)


def _defaults(controller: str) -> dict:
    """tuned field -> its default of the law's gains class, (6,) or (3,)."""
    spec = controller_spec(controller)
    g = spec.gains()
    return {name: np.asarray(getattr(g, name), float) for name in spec.tuned}


def published_path(controller: str, vehicle: str) -> Path:
    """config/gains/published/<vehicle>/<controller>.yaml; a RotorPy vehicle ("rotorpy:crazyflie")
    or a vehicle file's path is looked up by its bare name (crazyflie)."""
    name = Path(vehicle.split(":", 1)[-1]).stem
    return config_dir() / "gains" / "published" / name / f"{controller}.yaml"


def published(controller: str, vehicle: str):
    """(gains, source) the literature publishes for this law on this vehicle, or None."""
    p = published_path(controller, vehicle)
    if not p.is_file():
        return None
    return load_gains(controller, p), str(read_mapping(p, "gains file").get("source", p.name))


def bounds(controller, vehicle: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) per gene: BOUND_FACTOR of the law's default and of its published gains for
    `vehicle`, if any (module docstring)."""
    d = np.concatenate(list(_defaults(controller).values()))
    ref = published(controller, vehicle) if vehicle else None
    p = np.asarray(encode(controller, ref[0])) if ref else d
    return BOUND_FACTOR[0] * np.minimum(d, p), BOUND_FACTOR[1] * np.maximum(d, p)


def decode(controller: str, genes) -> object:
    """Gains object from a genome."""
    spec = controller_spec(controller)
    parts, i = {}, 0
    for name, d in _defaults(controller).items():
        parts[name] = tuple(float(g) for g in genes[i:i + len(d)])
        i += len(d)
    if i != len(genes):
        raise ConfigError(f"a {controller} genome has {i} genes, got {len(genes)}")
    return spec.gains(**parts)


def encode(controller: str, gains) -> list[float]:
    """Genome of a gains object (the inverse of decode)."""
    return [float(v) for name in controller_spec(controller).tuned for v in getattr(gains, name)]


@dataclass
class Evaluator:
    """Fitness of a population, flown on the batched core (experiments/batch.py; another
    plant than the paper's flies each flight headless in turn, about 1,000x slower): every
    genome of the list is a vehicle of one batch per scenario and seed; a genome's
    fitness is the mean over them of eq. (35), PENALTY if it diverged in any. flight: the
    controller, vehicle, trajectory and duration every candidate flies (its scenario is
    replaced by each of `scenarios`). Picklable, so a pool can evaluate parts of a
    population. evaluator(genomes) -> list of floats."""

    flight: Flight
    scenarios: tuple = (DEFAULT_SCENARIO,)
    seeds: tuple = (None,)              # noise seeds (scenarios with random disturbances)

    @property
    def controller(self) -> str:
        return self.flight.controller

    def __call__(self, genomes) -> list[float]:
        return evaluate([(self, genomes)])[0]

    def protocol(self) -> list[tuple]:
        """(the scenario's disturbance keys, Flight) of every flight of the fitness: each
        scenario, once per noise seed if it has random disturbances."""
        out = []
        for name in self.scenarios:
            flight = self.flight.replace(scenario=name)
            sc = load_scenario(name)
            random = any(k in sc.disturbances for k in ("noise", "turbulence"))
            for seed in (self.seeds if random else (None,)):
                out.append((tuple(sc.disturbances), flight if seed is None else flight.replace(noise_seed=int(seed))))
        return out

    def _one_by_one(self, gains: list) -> list[float]:
        """The fitness of each gains on a plant the batched core does not fly (RotorPy's):
        every flight of the protocol flown headless, one after another (closed_loop.fly)."""
        runs = [run for _, run in self.protocol()]
        out = []
        for g in gains:
            total = 0.0
            for flight in runs:
                try:
                    log = fly(flight, g)
                    total += PENALTY if log.diverged or not np.isfinite(log.fitness()) else log.fitness()
                except (ValueError, FloatingPointError, OverflowError, np.linalg.LinAlgError):
                    total += PENALTY
            out.append(float(min(total / len(runs), PENALTY)))
        return out


def evaluate(jobs: list[tuple[Evaluator, list]]) -> list[list[float]]:
    """The fitness of several populations at once: jobs [(evaluator, genomes)] -> one list
    of floats per job, each what evaluator(genomes) gives. On the paper plant, the flights
    of every job that can share a batch (fly_batch's batch_key and the same disturbance
    keys) fly as one, so that fitting every tuned file of a law on its vehicle costs about
    what one file does (the core's cost per step hardly grows with N at these sizes). A
    batch that fails numerically scores PENALTY for each of its jobs alone, as
    evaluator(genomes) would."""
    groups: dict[tuple, list] = {}
    for j, (ev, genomes) in enumerate(jobs):
        if ev.flight.plant != "paper":
            continue
        gains = [decode(ev.controller, g) for g in genomes]
        for keys, run in ev.protocol():
            groups.setdefault((keys, batch_key(run)), []).extend((j, run, g) for g in gains)
    total = [np.zeros(len(genomes)) for _, genomes in jobs]
    runs = [0] * len(jobs)
    final: dict[int, list[float]] = {}     # jobs scored on their own
    for cases in groups.values():
        cases = [c for c in cases if c[0] not in final]
        mine = sorted({j for j, _, _ in cases})
        if not cases:
            continue
        try:
            out = fly_batch([f for _, f, _ in cases], [g for _, _, g in cases])
        except ConfigError:
            raise
        except (ValueError, FloatingPointError, OverflowError, np.linalg.LinAlgError):
            for j in mine:     # the law or the plant failed numerically: whose, each job alone says
                final[j] = [PENALTY] * len(jobs[j][1]) if len(mine) == 1 else evaluate([jobs[j]])[0]
            continue
        f = np.where(out.diverged | ~np.isfinite(out.fitness), PENALTY, out.fitness)
        at = 0
        for j in mine:         # a job's cases are contiguous in a group, run by run, genome by genome
            n = sum(1 for c in cases if c[0] == j)
            total[j] += f[at:at + n].reshape(-1, len(jobs[j][1])).sum(0)
            runs[j] += n // len(jobs[j][1])
            at += n
    out = []
    for j, (ev, genomes) in enumerate(jobs):
        if j in final:
            out.append(final[j])
        elif ev.flight.plant != "paper":
            out.append(ev._one_by_one([decode(ev.controller, g) for g in genomes]))
        else:
            out.append([float(f) for f in np.minimum(total[j] / runs[j], PENALTY)])
    return out


def _exit_on_term(signum, frame):
    raise SystemExit(128 + signum)


def tune(flight: Flight, generations: int = 12, population: int = 24, seed: int = 1,
         workers: int = 1, initial=None, elite: int = 2, spread: float = 0.3, progress=None,
         scenarios: tuple = (DEFAULT_SCENARIO,), seeds: tuple = (None,)) -> dict:
    """Run the GA for flight's controller (on its vehicle, trajectory and duration).
    initial: a genome the first population spreads around (+-spread, relative), default
    the flight's gains file; or a list of genomes used as they are.
    Each generation is one batch per scenario and seed (Evaluator), split over `workers`
    processes. Returns {'best': genome, 'fitness': f, 'history': [best per generation]}."""
    rng = random.Random(seed)
    controller = flight.controller
    evaluate = Evaluator(flight, tuple(scenarios), tuple(seeds))
    lo, hi = bounds(controller, flight.vehicle)
    ref = published(controller, flight.vehicle)
    if initial is None:
        initial = encode(controller, flight.gains())
    if initial and isinstance(initial[0], (list, tuple, np.ndarray)):
        pop = [list(np.clip(g, lo, hi)) for g in initial][:population]
    else:
        pop = [list(np.clip(np.asarray(initial) * (1 + spread * np.array([rng.uniform(-1, 1) for _ in lo])), lo, hi))
               for _ in range(population)]
        pop[0] = list(np.clip(initial, lo, hi))
    if ref and population > 1:
        pop[1] = encode(controller, ref[0])       # inside the bounds by construction
    tb = base.Toolbox()
    tb.register("mate", tools.cxBlend, alpha=0.3)
    tb.register("mutate", tools.mutGaussian, mu=0.0, sigma=list(0.1 * (hi - lo)), indpb=0.2)
    pool = mp.get_context("spawn").Pool(workers) if workers > 1 else None
    # a SIGTERM ends the run through the `except` below, so the pool's workers end with it
    # (with the default handler they were left running as orphans)
    old_term = None
    if pool and threading.current_thread() is threading.main_thread():
        old_term = signal.signal(signal.SIGTERM, _exit_on_term)

    def mapper(fn, genomes):
        """fn over the population: one batch, or one batch per worker."""
        if not pool:
            return fn(genomes)
        parts = [genomes[i::workers] for i in range(workers)]
        out = [None] * len(genomes)
        for i, fits in enumerate(pool.map(fn, parts)):
            out[i::workers] = fits
        return out

    history = []
    try:
        fits = list(mapper(evaluate, pop))
        first = {"published": (ref[1], float(fits[1])) if ref and population > 1 else None}
        if fits[0] >= PENALTY and not isinstance(initial[0], (list, tuple, np.ndarray)):
            # the starting gains lose this vehicle (e.g. Table 2's on a lagging rotor): a
            # population spread around them is blind (every one scores PENALTY), so the
            # start is also tried scaled as a whole across the bounds' range
            at = range(population - len(RESCUE), population)
            for i, c in zip(at, RESCUE):
                pop[i] = list(np.clip(np.asarray(initial) * c, lo, hi))
            for i, f in zip(at, mapper(evaluate, [pop[i] for i in at])):
                fits[i] = f
            first["rescued"] = True
        for gen in range(generations):
            order = np.argsort(fits)
            elites = [list(pop[i]) for i in order[:elite]]
            # deap's crossover and mutation draw from the global `random`: seed it from the
            # run's own generator each generation so a seed gives the same run
            random.seed(rng.random())
            chosen = []
            for _ in range(population - elite):
                cand = rng.sample(range(len(pop)), 3)
                chosen.append(list(pop[min(cand, key=lambda i: fits[i])]))
            for i in range(0, len(chosen) - 1, 2):
                if rng.random() < 0.7:
                    chosen[i], chosen[i + 1] = tb.mate(chosen[i], chosen[i + 1])
            chosen = [list(np.clip(tb.mutate(c)[0] if rng.random() < 0.3 else c, lo, hi)) for c in chosen]
            new_fits = list(mapper(evaluate, chosen))
            pop = elites + chosen
            fits = [fits[i] for i in order[:elite]] + new_fits
            best = int(np.argmin(fits))
            history.append(float(fits[best]))
            if progress:
                progress(gen + 1, fits[best])
    except BaseException:
        if pool:
            pool.terminate()
            pool.join()
            pool = None
        raise
    finally:
        if pool:
            pool.close()
            pool.join()
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)
    best = int(np.argmin(fits))
    if not history:
        history.append(float(fits[best]))
    return {"best": [float(g) for g in pop[best]], "fitness": float(fits[best]), "history": history, **first}


def gains_document(flight: Flight, result: dict, argv: list, scenarios, seeds: int, generations: int,
                   population: int, seed: int, workers: int, wall: float) -> str:
    """The gains YAML of a tuning run: a header saying how it was made (the command, the
    protocol, the fitness history), the gains, and the law's options (they stay with it)."""
    controller = flight.controller
    gains = decode(controller, result["best"])
    protocol = "the paper's protocol" if list(scenarios) == ["basic"] else "the robust protocol"
    header = [f"# {controller} gains tuned by {protocol} (GA, fitness eq. 35 over {', '.join(scenarios)}; "
              f"noise seeds 1-{seeds}; vehicle {flight.vehicle}, trajectory {flight.trajectory})",
              f"# command: rmfc {' '.join(shlex.quote(a) for a in argv)}",
              f"# seed {seed}, {generations} generations x {population}, "
              f"{f'{flight.duration:g} s' if flight.duration else 'the trajectory'}'s horizon, {wall:.0f} s wall on "
              f"{workers} workers",
              f"# best fitness per generation: {', '.join(f'{h:.6f}' for h in result['history'])}"]
    if controller == "rmfc":
        rel = [abs(a / b - 1) for a, b in zip(list(gains.K_ES) + list(gains.K_DI), TABLE2_K_ES + TABLE2_K_DI)]
        header.append(f"# distance from Table 2: mean |relative difference| {np.mean(rel):.1%}, max {max(rel):.1%}")
    if result.get("rescued"):
        header.append(f"# the starting gains lost this vehicle: the first population also held them x {RESCUE}")
    if result.get("published"):
        header.append(f"# published gains ({result['published'][0]}) in the first population: fitness "
                      f"{result['published'][1]:.6f}")
    doc = {controller: gains_to_dict(gains)}
    # the protocol as data: what test_tuning re-flies to check the file beats its reference
    doc["tuned"] = {"plant": flight.plant, "vehicle": flight.vehicle, "trajectory": flight.trajectory,
                    "duration": float(flight.duration), "scenarios": list(scenarios), "seeds": int(seeds)}
    options = dict(file_options(controller, flight.gains_path or None))     # they stay with its gains
    if options:
        doc["options"] = options
    return "\n".join(header) + "\n" + yaml.safe_dump(doc, default_flow_style=None, sort_keys=False)
