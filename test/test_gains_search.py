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
import multiprocessing
from pathlib import Path

import numpy as np
import pytest
import yaml

from rmfc_ros.core.control.factory import controller_spec, controllers, load_gains
from rmfc_ros.core.flight import Flight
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


def test_every_tuned_gains_file_beats_its_published_gains_on_its_own_fitness():
    """Each file against the literature's gains for its vehicle (else the law's defaults),
    both on the file's own protocol. The paper plant's files fly as one batch per law
    (tuning.evaluate); RotorPy's, one flight at a time, spread over two processes."""
    jobs, names = [], []
    for path in TUNED:
        doc = yaml.safe_load(path.read_text())
        law, protocol = path.stem, doc["tuned"]
        flight = Flight(controller=law, vehicle=protocol["vehicle"], trajectory=protocol["trajectory"],
                        duration=protocol["duration"], gains_file=str(path), plant=protocol["plant"])
        ref = published(law, protocol["vehicle"])
        reference = ref[0] if ref else controller_spec(law).gains()
        fitness = Evaluator(flight, tuple(protocol["scenarios"]), tuple(range(1, protocol["seeds"] + 1)))
        jobs.append((fitness, [encode(law, load_gains(law, path)), encode(law, reference)]))
        names.append(f"{path.parent.name}/{law} against {'published' if ref else 'default'}")
    paper = [i for i, (ev, _) in enumerate(jobs) if ev.flight.plant == "paper"]
    other = [i for i in range(len(jobs)) if i not in paper]
    with multiprocessing.get_context("spawn").Pool(2) as pool:   # about 1,000x slower: genome by genome
        rotorpy = pool.starmap_async(Evaluator.__call__, [(jobs[i][0], [g]) for i in other for g in jobs[i][1]])
        scores = dict(zip(paper, evaluate([jobs[i] for i in paper])))
        flown = rotorpy.get()
    scores.update({i: [flown[2 * n][0], flown[2 * n + 1][0]] for n, i in enumerate(other)})
    assert len(scores) == len(TUNED) >= 30
    lost = [f"{names[i]}: {tuned:.6g} against {theirs:.6g}" for i, (tuned, theirs) in sorted(scores.items())
            if not tuned < theirs]
    assert not lost, lost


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
