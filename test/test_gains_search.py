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
"""A fair search: each law's tuning bounds hold the gains its literature publishes for the
vehicle, and every shipped tuned gains file beats them (or, without published gains, the
law's defaults the search starts from) on the fitness it was tuned on."""
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from rmfc_ros.core.control.factory import controller_spec, controllers, load_gains
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments.tuning import Evaluator, bounds, encode, evaluate, published, published_path

pytest.importorskip("deap")
REPO = Path(__file__).resolve().parents[1]
TUNED = sorted(p for p in (REPO / "config" / "gains").rglob("*.yaml")
               if "published" not in p.parts and "tuned" in (yaml.safe_load(p.read_text()) or {}))
PUBLISHED = sorted((REPO / "config" / "gains" / "published").rglob("*.yaml"))


def test_every_published_file_says_where_it_comes_from_and_is_inside_the_bounds():
    assert PUBLISHED
    for p in PUBLISHED:
        law, vehicle = p.stem, p.parent.name
        assert law in controllers(), p
        gains, source = published(law, vehicle)
        assert source and source != p.name, f"{p}: no source"
        lo, hi = bounds(law, vehicle)
        genome = np.asarray(encode(law, gains))
        assert np.all(lo <= genome) and np.all(genome <= hi), p
    # a RotorPy vehicle finds its published gains by its bare name
    assert published_path("se3", "rotorpy:crazyflie") == published_path("se3", "crazyflie")


def _job(path: Path):
    """(the file's fitness on its own protocol, [its genome, the reference's], a name): the
    reference is the literature's gains for its vehicle, else the law's defaults."""
    doc = yaml.safe_load(path.read_text())
    law, protocol = path.stem, doc["tuned"]
    flight = Flight(controller=law, vehicle=protocol["vehicle"], trajectory=protocol["trajectory"],
                    duration=protocol["duration"], gains_file=str(path), plant=protocol["plant"])
    ref = published(law, protocol["vehicle"])
    reference = ref[0] if ref else controller_spec(law).gains()
    fitness = Evaluator(flight, tuple(protocol["scenarios"]), tuple(range(1, protocol["seeds"] + 1)))
    name = f"{path.parent.name}/{law} against {'published' if ref else 'default'}"
    return fitness, [encode(law, load_gains(law, path)), encode(law, reference)], name


def test_every_paper_plant_tuned_file_beats_its_published_gains_on_its_own_fitness():
    """Every file tuned on the paper plant against the literature's gains for its vehicle
    (else the law's defaults), both on the file's own protocol, as one batch per law
    (tuning.evaluate)."""
    jobs = [_job(p) for p in TUNED if yaml.safe_load(p.read_text())["tuned"]["plant"] == "paper"]
    assert len(jobs) >= 28
    scores = evaluate([(ev, genomes) for ev, genomes, _ in jobs])
    lost = [f"{name}: {tuned:.6g} against {theirs:.6g}" for (_, _, name), (tuned, theirs) in zip(jobs, scores)
            if not tuned < theirs]
    assert not lost, lost


def _recorded(path: Path) -> tuple[list[float], float | None]:
    """What a tuned file's header records: the best fitness per generation, and the
    published gains' (None where the search did not start from them)."""
    text = path.read_text()
    best = re.search(r"^# best fitness per generation: (.*)$", text, re.M).group(1)
    theirs = re.search(r"^# published gains .* fitness ([0-9.]+)$", text, re.M)
    return [float(v) for v in best.split(", ")], float(theirs.group(1)) if theirs else None


def test_a_rotorpy_plant_tuned_file_beats_rotorpy_own_gains_as_its_header_records():
    """On RotorPy's plant a fitness is about 1,000x dearer (flight by flight, no batch): the
    SE(3) file is the one re-flown, against RotorPy's own published gains, and both values
    are what its header recorded when `rmfc tune` wrote it; the other RotorPy-plant files'
    headers show the search's best never got worse."""
    rotorpy = [p for p in TUNED if yaml.safe_load(p.read_text())["tuned"]["plant"] == "rotorpy"]
    assert len(rotorpy) >= 6
    for path in rotorpy:
        history, _ = _recorded(path)
        assert all(b <= a for a, b in zip(history, history[1:])), path
    path = next(p for p in rotorpy if p.stem == "se3")
    fitness, genomes, name = _job(path)
    tuned, theirs = (fitness([g])[0] for g in genomes)
    history, recorded_theirs = _recorded(path)
    assert tuned == pytest.approx(history[-1], abs=1e-6) and theirs == pytest.approx(recorded_theirs, abs=1e-6)
    assert tuned < theirs, f"{name}: {tuned:.6g} against {theirs:.6g}"


def test_a_search_whose_start_loses_the_vehicle_starts_from_it_scaled():
    """Table 2's R-MFC gains lose RotorPy's Crazyflie (72 ms motor lag) and so does every
    gains file around them: the search tries the start scaled across its bounds, and finds
    gains that fly (one generation of 8, the noise-free basic fitness)."""
    from rmfc_ros.experiments.tuning import PENALTY, tune
    flight = Flight(controller="rmfc", vehicle="rotorpy:crazyflie", duration=20.0)
    start = encode("rmfc", load_gains("rmfc"))
    assert Evaluator(flight)([start]) == [PENALTY]
    r = tune(flight, generations=1, population=8, seed=1, initial=start)
    assert r.get("rescued") and r["fitness"] < PENALTY


def test_a_search_on_another_plant_flies_each_candidate_there():
    """The fitness on RotorPy's plant is its flights' eq. 35, one by one (no batched core)."""
    from rmfc_ros.experiments.closed_loop import fly
    flight = Flight(controller="se3", plant="rotorpy", duration=4.0)
    gains = published("se3", flight.vehicle)[0]
    (f,) = Evaluator(flight)([encode("se3", gains)])
    assert f == pytest.approx(fly(flight.replace(scenario="basic"), gains).fitness(), rel=1e-12)


def test_tuning_refuses_an_unknown_controller_and_penalises_only_divergence(monkeypatch):
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.experiments.tuning import PENALTY, Evaluator, bounds, decode
    with pytest.raises(ConfigError):
        decode("pid", [1.0] * 12)
    with pytest.raises(ConfigError):
        Evaluator(Flight(controller="pid", duration=1.0))([[1.0] * 12])
    with pytest.raises(ConfigError):     # a configuration error is not a bad genome
        Evaluator(Flight(duration=1.0, vehicle="no_such_vehicle"))([list(bounds("rmfc")[0])])
    lo, _ = bounds("rmfc")
    assert Evaluator(Flight(duration=2.0))([list(lo)])[0] < PENALTY
    import rmfc_ros.experiments.batch as batch

    def fails(exc):
        def simulate_batch(*a, **k):
            raise exc
        return simulate_batch
    monkeypatch.setattr(batch, "simulate_batch", fails(ValueError("non-finite measurement or estimate")))
    assert Evaluator(Flight(duration=2.0))([list(lo)]) == [PENALTY]     # a numerical failure: diverged
    monkeypatch.setattr(batch, "simulate_batch", fails(TypeError("a bug")))
    with pytest.raises(TypeError):                                     # a bug is not a bad genome
        Evaluator(Flight(duration=2.0))([list(lo)])


def test_populations_evaluated_together_score_as_each_alone_and_a_failure_stays_its_own(monkeypatch):
    """tuning.evaluate flies several Evaluators' flights in shared batches: each population
    scores what its Evaluator gives alone, and a numerical failure in one job's flights
    costs that job alone (the other keeps its real score)."""
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.experiments.tuning import PENALTY, Evaluator, bounds, evaluate
    lo, hi = bounds("rmfc")
    genomes = [list(lo), list((lo + hi) / 2)]
    jobs = [(Evaluator(Flight(duration=2.0, vehicle=v), ("basic", "noise"), (1, 2)), genomes)
            for v in ("ardrone", "crazyflie")]
    alone = [ev(g) for ev, g in jobs]
    assert np.allclose(evaluate(jobs), alone, rtol=1e-12, atol=0)
    import rmfc_ros.experiments.batch as batch
    real = batch.simulate_batch

    def fails_on_the_crazyflie(cases, *a, **k):
        if any(c.vehicle.name == "crazyflie" for c in cases):
            raise FloatingPointError("overflow")
        return real(cases, *a, **k)
    monkeypatch.setattr(batch, "simulate_batch", fails_on_the_crazyflie)
    ardrone, crazyflie = evaluate(jobs)
    assert np.allclose(ardrone, alone[0], rtol=1e-12, atol=0) and crazyflie == [PENALTY, PENALTY]
