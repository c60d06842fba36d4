"""The paper's tuning protocol (section V): a genetic algorithm on the basic scenario,
headless, fitness eq. (35) -- the time-averaged squared position and attitude error --
gains then frozen for every scenario. deap supplies the operators.

Genome per controller: R-MFC K_ES, K_DI (12 genes; kappa stays 0); MFC K_P, K_D and
alpha as multiples of Bc for the position and attitude rows (14); BS a1, a2 per channel
(12). Bounds: each gain within BOUND_FACTOR of its untuned default (Table 2, or
sqrt(K_ES - 1) for BS), alpha within [0.5, 2] Bc. Wider bounds let the noise-free basic
fitness push the gains to bandwidths that diverge under the noise scenario (measured:
with K in [1, 80] all three controllers diverged under noise) -- a choice (README).
A run that diverges or leaves the square scores PENALTY.
"""
from __future__ import annotations

import multiprocessing as mp
import random
from dataclasses import dataclass

import numpy as np
from deap import base, tools

from rmfc_ros.core.control.base import TABLE2_K_DI, TABLE2_K_ES, BSGains, MFCGains, RMFCGains
from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.model import NominalModel

PENALTY = 1e3

BOUND_FACTOR = (0.5, 1.5)
_BS = [float(np.sqrt(k - 1.0)) for k in TABLE2_K_ES]
# gene name -> the default each of its genes is bounded around (x, y, z, phi, theta, psi)
GENOMES = {
    "rmfc": [("K_ES", list(TABLE2_K_ES)), ("K_DI", list(TABLE2_K_DI))],
    "mfc": [("K_P", list(TABLE2_K_ES)), ("K_D", list(TABLE2_K_DI)), ("alpha_scale", None)],
    "bs": [("a1", _BS), ("a2", _BS)],
}


def _sizes(controller):
    return [(n, 2 if n == "alpha_scale" else 6) for n, _ in GENOMES[controller]]


def bounds(controller) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = [], []
    for name, default in GENOMES[controller]:
        if default is None:          # alpha scale of the position and attitude rows
            lo += [0.5, 0.5]
            hi += [2.0, 2.0]
        else:
            lo += [BOUND_FACTOR[0] * d for d in default]
            hi += [BOUND_FACTOR[1] * d for d in default]
    return np.array(lo), np.array(hi)


def decode(controller: str, genes) -> object:
    """Gains object from a genome."""
    parts, i = {}, 0
    for name, k in _sizes(controller):
        parts[name] = [float(g) for g in genes[i:i + k]]
        i += k
    if controller == "rmfc":
        return RMFCGains(K_ES=tuple(parts["K_ES"]), K_DI=tuple(parts["K_DI"]))
    if controller == "mfc":
        b = NominalModel().input_gain
        s = parts["alpha_scale"]
        alpha = tuple(b[j] * (s[0] if j < 3 else s[1]) for j in range(6))
        return MFCGains(K_P=tuple(parts["K_P"]), K_D=tuple(parts["K_D"]), alpha=alpha)
    return BSGains(a1=tuple(parts["a1"]), a2=tuple(parts["a2"]))


def encode(controller: str, gains) -> list[float]:
    """Genome of a gains object (the inverse of decode)."""
    if controller == "rmfc":
        return list(gains.K_ES) + list(gains.K_DI)
    if controller == "mfc":
        b = NominalModel().input_gain
        alpha = b if gains.alpha is None else np.asarray(gains.alpha)
        return list(gains.K_P) + list(gains.K_D) + [float(alpha[0] / b[0]), float(alpha[3] / b[3])]
    return list(gains.a1) + list(gains.a2)


@dataclass
class Evaluator:
    """Picklable fitness function for worker processes."""

    controller: str
    duration: float = 40.0

    def __call__(self, genes) -> float:
        from rmfc_ros.experiments.closed_loop import simulate
        from rmfc_ros.core.scenario import load_scenario
        try:
            log = simulate(load_scenario("basic"), ControlOptions(controller=self.controller),
                           decode(self.controller, genes), duration=self.duration)
        except Exception:
            return PENALTY
        n = int(round(self.duration / 0.01)) + 1
        if len(log.t) < n or not np.all(np.isfinite(log.q_true)):
            return PENALTY
        f = log.fitness()
        return f if np.isfinite(f) else PENALTY


def tune(controller: str, generations: int = 12, population: int = 24, seed: int = 1,
         workers: int = 1, initial=None, duration: float = 40.0, elite: int = 2,
         spread: float = 0.3, progress=None) -> dict:
    """Run the GA. initial: a genome the first population spreads around (+-spread,
    relative), default the current gains file; or a list of genomes used as they are.
    Returns {'best': genome, 'fitness': f, 'history': [best fitness per generation]}."""
    rng = random.Random(seed)
    lo, hi = bounds(controller)
    if initial is None:
        from rmfc_ros.core.control.factory import load_gains
        initial = encode(controller, load_gains(controller))
    if initial and isinstance(initial[0], (list, tuple, np.ndarray)):
        pop = [list(np.clip(g, lo, hi)) for g in initial][:population]
    else:
        pop = [list(np.clip(np.asarray(initial) * (1 + spread * np.array([rng.uniform(-1, 1) for _ in lo])), lo, hi))
               for _ in range(population)]
        pop[0] = list(np.clip(initial, lo, hi))
    tb = base.Toolbox()
    tb.register("mate", tools.cxBlend, alpha=0.3)
    tb.register("mutate", tools.mutGaussian, mu=0.0, sigma=list(0.1 * (hi - lo)), indpb=0.2)
    evaluate = Evaluator(controller, duration)
    pool = mp.get_context("spawn").Pool(workers) if workers > 1 else None
    mapper = pool.map if pool else map
    history = []
    try:
        fits = list(mapper(evaluate, pop))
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
    finally:
        if pool:
            pool.close()
            pool.join()
    best = int(np.argmin(fits))
    if not history:
        history.append(float(fits[best]))
    return {"best": [float(g) for g in pop[best]], "fitness": float(fits[best]), "history": history}
