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
"""rmfc sweep: Monte Carlo flights as Dask tasks, through a real scheduler and workers on
127.0.0.1; a killed worker or a killed sweep ends with every row exactly once."""
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments.sweep import load_spec, plan, run_chunk, run_sweep

BIN = Path(sys.executable).parent
SPEC = """controllers: [rmfc, bs]
scenarios: [payload, noise]
runs: {runs}
seed: 3
duration: {duration}
chunk: {chunk}
distributions:
  mass_factor: {{uniform: [1.1, 1.6]}}
  noise_amplitude: {{normal: [0.005, 0.002]}}
"""


def spec_file(tmp_path, runs=6, duration=2.0, chunk=3, name="spec.yaml"):
    f = tmp_path / name
    f.write_text(SPEC.format(runs=runs, duration=duration, chunk=chunk))
    return f


def rows(out):
    """The flights, sorted, NaN as None (NaN != NaN would fail any comparison)."""
    t = pq.read_table(Path(out) / "flights.parquet").to_pylist()
    t = [{k: (None if isinstance(v, float) and np.isnan(v) else v) for k, v in r.items()} for r in t]
    return sorted(t, key=lambda r: (r["cell"], r["run"]))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster(tmp_path):
    """A dask scheduler and two worker processes, all on 127.0.0.1, started here."""
    port = free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    time.sleep(1.5)
    for _ in range(2):
        procs.append(subprocess.Popen([str(BIN / "dask"), "worker", addr, "--nthreads", "1", "--nworkers", "1",
                                       "--host", "127.0.0.1", "--no-dashboard", "--no-nanny"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    from distributed import Client
    with Client(addr, timeout=30) as c:
        c.wait_for_workers(2, timeout=60)
    yield addr, procs
    for p in procs:
        if p.poll() is None:
            p.kill()
        p.wait()


def test_a_sweep_on_a_real_scheduler_gives_the_local_rows(tmp_path, dask_cluster):
    addr, _ = dask_cluster
    spec = load_spec(spec_file(tmp_path))
    local = run_sweep(spec, tmp_path / "local", workers=2)
    remote = run_sweep(spec, tmp_path / "remote", scheduler=addr)
    assert local["flights"] == remote["flights"] == 2 * 2 * 6
    assert rows(tmp_path / "local") == rows(tmp_path / "remote")
    r = rows(tmp_path / "local")
    assert {(x["cell"], x["run"]) for x in r} == {(c, k) for c in range(4) for k in range(6)}
    assert all(1.1 <= x["mass_factor"] <= 1.6 for x in r)
    assert (tmp_path / "local" / "summary.csv").read_text().count("\n") == 5
    assert (tmp_path / "local" / "ecdf_ise.png").stat().st_size > 0


def test_rows_do_not_depend_on_the_chunking(tmp_path):
    a = run_chunk(plan(load_spec(spec_file(tmp_path, chunk=6, name="a.yaml")))[0])
    b = [r for c in plan(load_spec(spec_file(tmp_path, chunk=2, name="b.yaml")))[:3] for r in run_chunk(c)]
    assert [x["ise"] for x in a] == [x["ise"] for x in b] and len(a) == 6
    assert [x["noise_seed"] for x in a] == [x["noise_seed"] for x in b]


def test_a_worker_killed_mid_sweep_costs_only_its_chunk(tmp_path, dask_cluster):
    addr, procs = dask_cluster
    spec = load_spec(spec_file(tmp_path, runs=12, duration=4.0, chunk=2))
    out = tmp_path / "out"
    killer = subprocess.Popen([sys.executable, "-c", f"""
import time, os, signal, pathlib
d = pathlib.Path({str(out / 'chunks')!r})
while not (d.is_dir() and any(d.glob('*.parquet'))):
    time.sleep(0.05)
os.kill({procs[1].pid}, signal.SIGKILL)
"""])
    r = run_sweep(spec, out, scheduler=addr)
    killer.wait(timeout=60)
    assert procs[1].poll() is not None          # the worker did die mid-sweep
    got = rows(out)
    assert len(got) == r["flights"] == 2 * 2 * 12
    assert len({(x["cell"], x["run"]) for x in got}) == len(got)
    # every chunk the killed worker had started was flown again and is counted as such
    marks = {m.stem: m.read_text().split() for m in (out / "chunks").glob("*.attempts")}
    cut = {name for name, pids in marks.items() if str(procs[1].pid) in pids[:-1]}
    assert set(r["retried"]) == {name for name, pids in marks.items() if len(pids) > 1} >= cut
    assert r["retried"] or str(procs[1].pid) not in {p for pids in marks.values() for p in pids}
    assert got == rows_of_a_clean_sweep(spec, tmp_path)


def rows_of_a_clean_sweep(spec, tmp_path):
    run_sweep(spec, tmp_path / "clean", workers=2)
    return rows(tmp_path / "clean")


def test_a_killed_sweep_resumes_without_redoing_or_losing_a_row(tmp_path):
    f = spec_file(tmp_path, runs=16, duration=4.0, chunk=2)
    out = tmp_path / "out"
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    p = subprocess.Popen([str(BIN / "rmfc"), "sweep", str(f), "--out", str(out), "--workers", "2"], env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    chunks = out / "chunks"
    end = time.monotonic() + 120
    while not (chunks.is_dir() and len(list(chunks.glob("*.parquet"))) >= 3):
        assert time.monotonic() < end and p.poll() is None
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGKILL)            # the sweep and its local cluster
    p.wait()
    before = {c.name: c.stat().st_mtime_ns for c in chunks.glob("*.parquet")}
    total = len(plan(load_spec(f)))      # 4 cells x 8 chunks
    assert 3 <= len(before) < total and not (out / "flights.parquet").exists()
    r = run_sweep(load_spec(f), out, workers=2)
    assert r["skipped"] == len(before) and r["run"] == total - len(before)
    assert all(chunks.joinpath(n).stat().st_mtime_ns == t for n, t in before.items())   # not redone
    got = rows(out)
    assert len(got) == 2 * 2 * 16 and len({(x["cell"], x["run"]) for x in got}) == len(got)


@pytest.mark.parametrize("text, word", [
    ("controllers: [rmfc]\nscenarios: [basic]\nrun: 3\n", "run"),
    ("controllers: [pid]\nscenarios: [basic]\n", "pid"),
    ("controllers: [rmfc]\nscenarios: [basic]\ndistributions: {mass: {uniform: [1, 2]}}\n", "mass"),
    ("controllers: [rmfc]\nscenarios: [basic]\ndistributions: {mass_factor: {uniform: [2, 1]}}\n", "mass_factor"),
    ("controllers: [rmfc]\nscenarios: [basic]\ndistributions: {wind_phase: {normal: [0, 1]}}\n", "wind"),
    ("controllers: [rmfc]\n", "scenarios"),
    ("[1, 2", "YAML"),
])
def test_a_bad_spec_is_one_line_and_exit_2(tmp_path, text, word):
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=word):
        load_spec(f)
    p = subprocess.run([str(BIN / "rmfc"), "sweep", str(f), "--out", str(tmp_path / "o")], capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()


def test_every_law_flies_the_same_draws_and_is_tested_against_rmfc_paired(tmp_path):
    import csv
    f = tmp_path / "paired.yaml"
    f.write_text("controllers: [rmfc, bs]\nscenarios: [payload]\nruns: 8\nseed: 5\nduration: 8.0\n"
                 "distributions:\n  mass_factor: {uniform: [1.0, 1.4]}\n")
    run_sweep(load_spec(f), tmp_path / "out", workers=1)
    r = rows(tmp_path / "out")
    by = {(x["controller"], x["run"]): x for x in r}
    for k in range(8):
        assert by[("rmfc", k)]["mass_factor"] == by[("bs", k)]["mass_factor"]
        assert by[("rmfc", k)]["noise_seed"] == by[("bs", k)]["noise_seed"]
    summary = {x["controller"]: x for x in csv.DictReader(open(tmp_path / "out" / "summary.csv"))}
    assert summary["rmfc"]["wilcoxon_p_vs_rmfc"] == ""
    assert float(summary["bs"]["wilcoxon_p_vs_rmfc"]) < 0.01      # BS sags under every payload


def test_a_gains_directory_flies_its_own_gains_and_a_missing_file_is_one_line(tmp_path):
    import yaml
    (tmp_path / "g").mkdir()
    (tmp_path / "g" / "bs.yaml").write_text(yaml.safe_dump({"bs": {"a1": [1.0] * 6, "a2": [1.0] * 6}}))
    base = "controllers: [bs]\nscenarios: [basic]\nruns: 2\nseed: 1\nduration: 4.0\n"
    (tmp_path / "own.yaml").write_text(base + "gains: g\n")
    (tmp_path / "none.yaml").write_text(base)
    own = run_chunk(plan(load_spec(tmp_path / "own.yaml"))[0])
    default = run_chunk(plan(load_spec(tmp_path / "none.yaml"))[0])
    assert own[0]["ise"] > 2 * default[0]["ise"]            # a1 = a2 = 1: a slow loop
    (tmp_path / "bad.yaml").write_text(base.replace("[bs]", "[bs, rmfc]") + "gains: g\n")
    with pytest.raises(ConfigError, match="rmfc.yaml"):
        load_spec(tmp_path / "bad.yaml")
