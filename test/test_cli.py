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
"""The `rmfc` command as a user runs it: output, files and errors."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def rmfc(*args, **kw):
    return subprocess.run([sys.executable, "-m", "rmfc_ros.cli", *args], capture_output=True,
                          text=True, timeout=300, **kw)


def test_run_headless_prints_ise_and_isci():
    p = rmfc("run", "--headless", "--scenario", "basic", "--controller", "bs")
    assert p.returncode == 0, p.stderr
    assert "ISE=" in p.stdout and "ISCI=" in p.stdout


def test_run_flies_its_duration_and_compares_with_the_paper_only_over_the_whole_square():
    p = rmfc("run", "--headless", "--duration", "2.5", "--controller", "bs")
    assert p.returncode == 0, p.stderr
    full = rmfc("run", "--headless", "--controller", "bs")
    isci = lambda out: float(out.split("ISCI=")[1].split()[0])      # noqa: E731
    assert 0 < isci(p.stdout) < 0.1 * isci(full.stdout)
    assert "paper:" not in p.stdout and "paper: ISE=0.152" in full.stdout
    bad = rmfc("run", "--headless", "--duration", "-1")
    assert bad.returncode == 2 and "duration must be" in bad.stderr and "Traceback" not in bad.stderr


def test_every_option_of_every_command_says_what_it_is():
    from rmfc_ros.cli.commands import build_parser
    missing = []
    for name, sub in build_parser()._subparsers._group_actions[0].choices.items():
        missing += [f"{name} {a.dest}" for a in sub._actions if not a.help and a.dest != "help"]
    assert missing == []


def test_make_first_flies_through_ros_records_scores_plots_and_says_what_next(tmp_path):
    """The README's first command: one flight through the nodes, its bag, its score from
    the bag, its plots, and what to run next."""
    repo = Path(__file__).resolve().parent.parent
    if not (repo / ".venv" / "bin" / "rmfc").exists():
        pytest.skip("make first uses the Makefile's .venv, which this checkout does not have")
    bag = tmp_path / "first"
    p = subprocess.run(["make", "-s", "-C", str(repo), "first", f"FIRST={bag}"], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    assert f"{bag}: ISE=" in p.stdout and "(4001 samples, 40.00 s)" in p.stdout and "next:" in p.stdout
    assert (bag / "metadata.yaml").is_file() and (tmp_path / "first-plots" / "figure3_errors.png").is_file()


def test_unknown_scenario_is_a_clear_error():
    p = rmfc("run", "--headless", "--scenario", "windy")
    assert p.returncode == 2
    assert "unknown scenario 'windy'" in p.stderr and "Traceback" not in p.stderr


def test_a_usage_error_is_one_line_naming_the_help():
    for args, what in ((("table", "--out", "x", "--controllers", "foo"), "invalid choice: 'foo'"),
                       (("run", "--duration", "x"), "invalid float value: 'x'"), ((), "required: command")):
        p = rmfc(*args)
        (line,) = p.stderr.strip().splitlines()
        assert p.returncode == 2 and what in line and line.endswith("--help` lists the options)"), p.stderr


def test_bad_gains_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "g.yaml"
    bad.write_text("rmfc:\n  K_ES: [1, 2, 3]\n")
    p = rmfc("run", "--headless", "--gains", str(bad))
    assert p.returncode == 2 and "K_ES must have 6 entries" in p.stderr


def test_table_cells_are_medians_of_paired_flights_beside_the_paper(tmp_path):
    import numpy as np
    # the paper's protocol (its gains), where BS has no integral action to hold a payload with
    p = rmfc("table", "--headless", "--out", str(tmp_path), "--runs", "3", "--scenarios", "basic", "payload",
             "--controllers", "rmfc", "bs", "ibs", "--noise-levels", "0.01", "0.05", "--noise-runs", "2",
             "--gains", str(ROOT / "config" / "gains" / "paper"))
    assert p.returncode == 0, p.stderr
    t = json.loads((tmp_path / "table.json").read_text())
    runs, cells = t["runs"], {(c["scenario"], c["controller"], c["profile"]): c for c in t["cells"]}
    assert len(runs) == 2 * 3 * 2 * 3 + 2 * 2 * 3 and len(cells) == 2 * 3 * 2
    for (s, c, prof), cell in cells.items():
        mine = [r for r in runs if (r["scenario"], r["controller"], r["profile"]) == (s, c, prof)]
        ok = [r["ise"] for r in mine if not r["diverged"]]
        assert cell["flights"] == 3 and cell["diverged"] == 3 - len(ok)
        assert cell["ise_median"] == pytest.approx(np.median(ok))
        assert cell["ise_q1"] <= cell["ise_median"] <= cell["ise_q3"]
        assert (cell["p_vs_rmfc"] is None) == (c == "rmfc")
    # paired: run i is the same draw for every controller and profile
    for i in (1, 2, 3):
        draws = {(r["mass_factor"], r["inertia_factor"], r["noise_seed"]) for r in runs
                 if r["scenario"] == "payload" and r["run"] == i}
        assert len(draws) == 1
    assert len({r["mass_factor"] for r in runs if r["scenario"] == "payload" and r["profile"] == "full"}) == 3
    from rmfc_ros.experiments.runs import model_draws
    assert model_draws("payload", 2) == model_draws("payload", 3)[:2]   # run i's draw does not depend on --runs
    # BS sags under payload in every flight: its median is far above R-MFC's, as printed or not
    for prof in ("full", "as printed"):
        assert cells[("payload", "bs", prof)]["ise_median"] > 10 * cells[("payload", "rmfc", prof)]["ise_median"]
    assert cells[("basic", "rmfc", "full")]["paper_ise"] == 0.0425
    assert cells[("basic", "rmfc", "as printed")]["ise_ratio"] == pytest.approx(
        cells[("basic", "rmfc", "as printed")]["ise_median"] / 0.0425)
    curve = {(c["controller"], c["noise_amplitude"]): c for c in t["noise_curve"]}
    assert len(curve) == 6 and all(c["flights"] == 2 for c in curve.values())
    md = (tmp_path / "table.md").read_text()
    assert "## Profiles side by side" in md and "| basic | R-MFC |" in md and "Nc = 0.05" in md
    for png in ("box_full.png", "box_as_printed.png", "noise_curve.png"):
        assert (tmp_path / "plots" / png).stat().st_size > 10_000


def test_table_gains_directory_is_what_flies(tmp_path):
    import yaml
    gdir = tmp_path / "g"
    gdir.mkdir()
    (gdir / "bs.yaml").write_text(yaml.safe_dump({"bs": {"a1": [0.5] * 6, "a2": [0.5] * 6}}))
    args = ("table", "--headless", "--runs", "1", "--scenarios", "basic", "--controllers", "bs",
            "--profiles", "full", "--noise-levels")
    mine = rmfc(*args, "--out", str(tmp_path / "a"), "--gains", str(gdir))
    default = rmfc(*args, "--out", str(tmp_path / "b"))
    assert mine.returncode == 0 and default.returncode == 0, mine.stderr + default.stderr
    ise = [json.loads((tmp_path / d / "table.json").read_text())["runs"][0]["ise"] for d in "ab"]
    assert ise[0] > 10 * ise[1]      # the slow gains track worse
    missing = rmfc(*args, "--out", str(tmp_path / "c"), "--gains", str(tmp_path / "nowhere"))
    assert missing.returncode == 2 and "does not exist" in missing.stderr and "Traceback" not in missing.stderr
    bad = rmfc(*args[:-1], "--runs", "0", "--out", str(tmp_path / "d"))
    assert bad.returncode == 2 and "--runs must be at least 1" in bad.stderr


def test_a_shorter_table_flies_its_duration_and_is_never_set_beside_table_3(tmp_path):
    """--duration: every flight that long; Table 3 integrates over the whole square, so its
    values stand beside a cell only at the square's 40 s; another length is another table."""
    args = ("table", "--headless", "--runs", "2", "--scenarios", "basic", "--controllers", "rmfc",
            "--profiles", "full", "--noise-levels")
    short = rmfc(*args, "--out", str(tmp_path / "s"), "--duration", "5")
    whole = rmfc(*args, "--out", str(tmp_path / "w"))
    assert short.returncode == 0 and whole.returncode == 0, short.stderr + whole.stderr
    s, w = (json.loads((tmp_path / d / "table.json").read_text()) for d in "sw")
    assert [r["seconds"] for r in s["runs"]] == [5.0, 5.0] and [r["seconds"] for r in w["runs"]] == [40.0, 40.0]
    assert s["cells"][0]["paper_ise"] is None and w["cells"][0]["paper_ise"] == 0.0425
    assert all(a["ise"] < b["ise"] for a, b in zip(s["runs"], w["runs"]))
    other = rmfc(*args, "--out", str(tmp_path / "s"))
    assert other.returncode == 2 and "holds another table" in other.stderr
    bad = rmfc(*args, "--out", str(tmp_path / "b"), "--duration", "-1")
    assert bad.returncode == 2 and "duration must be" in bad.stderr and "Traceback" not in bad.stderr


def test_a_table_whose_panel_lost_every_flight_is_written_with_that_panel_saying_so(tmp_path):
    """R-MFC with eq. 8 as printed loses every flight under eq. 38's gust: the table and its
    box plot are written (the panel says every flight was lost), and nothing is a traceback."""
    p = rmfc("table", "--headless", "--runs", "1", "--controllers", "rmfc", "--scenarios", "wind",
             "--profiles", "as printed", "--noise-levels", "--out", str(tmp_path))
    assert p.returncode == 0 and "Traceback" not in p.stderr, p.stderr[-2000:]
    (cell,) = json.loads((tmp_path / "table.json").read_text())["cells"]
    assert cell["failure_rate"] == 1.0
    assert (tmp_path / "plots" / "box_as_printed.png").stat().st_size > 0


def test_ros_table_values_equal_rmfc_score_on_its_bags_and_the_headless_flight(tmp_path):
    out = tmp_path / "t"
    args = ("--scenarios", "payload", "--controllers", "bs", "rmfc", "--runs", "2", "--profiles", "full",
            "--noise-levels", "--duration", "10")
    p = rmfc("table", "--ros-all", "--out", str(out), *args, "--workers", "2")
    assert p.returncode == 0, p.stderr
    t = json.loads((out / "table.json").read_text())
    runs = t["runs"]
    assert len(runs) == 4
    for r in runs:
        s = rmfc("score", "--json", r["bag"])
        assert s.returncode == 0, s.stderr
        scored = json.loads(s.stdout)[0]
        assert scored["ise"] == r["ise"] and scored["isci"] == r["isci"]
    # the drawn mass and inertia reached the plant: the ROS flights are the headless ones
    h = rmfc("table", "--headless", "--out", str(tmp_path / "h"), *args)
    assert h.returncode == 0, h.stderr
    headless = {(r["controller"], r["run"]): r for r in json.loads((tmp_path / "h" / "table.json").read_text())["runs"]}
    for r in runs:
        assert r["ise"] == pytest.approx(headless[(r["controller"], r["run"])]["ise"], rel=1e-9)
    cell = next(c for c in t["cells"] if c["controller"] == "rmfc")
    assert cell["flights"] == 2 and cell["paper_ise"] is None      # 10 s: not Table 3's integral
    for png in ("figure3_errors.png", "figure4_inputs.png", "path_xy.png", "disturbance_R-MFC.png"):
        assert (out / "plots" / "payload" / png).exists()
    assert (out / "plots" / "box_full.png").exists()
    assert "| payload | R-MFC |" in (out / "table.md").read_text()
    other = rmfc("table", "--out", str(out), "--scenarios", "payload")
    assert other.returncode == 2 and "holds another table" in other.stderr


def test_the_default_table_flies_the_statistics_headless_and_run_1_through_ros_and_resumes(tmp_path):
    """`make run`'s route: every flight on the batched core, run 1 of each cell also through
    the ROS nodes, compared with its twin; killed during a ROS flight and run again, it
    flies only what is missing and keeps the cut bag."""
    import signal
    out = tmp_path / "t"
    cmd = [sys.executable, "-m", "rmfc_ros.cli", "table", "--out", str(out), "--scenarios", "payload",
           "--controllers", "bs", "rmfc", "--runs", "3", "--profiles", "full", "--noise-levels", "--workers", "1",
           "--duration", "20"]
    first = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    deadline = time.monotonic() + 120
    while not list(out.glob("payload-*-run01/*.mcap")):
        assert time.monotonic() < deadline and first.poll() is None, first.stderr.read()
        time.sleep(0.05)
    time.sleep(1.0)
    os.killpg(first.pid, signal.SIGKILL)          # mid-flight: the table and its nodes
    first.wait()
    rows = (out / "rows.jsonl").read_text().splitlines()
    assert len(rows) == 6                           # the headless statistics were done
    p = rmfc("table", *cmd[4:])
    assert p.returncode == 0, p.stderr
    assert "0 flights on the batched core, 2 through ROS" in p.stderr and "done by an earlier run" in p.stderr
    assert [f.name.endswith(".interrupted") for f in (out / "failed").iterdir()] == [True]
    t = json.loads((out / "table.json").read_text())
    assert len(t["runs"]) == 6 and len(t["ros_runs"]) == 2
    for r in t["ros_runs"]:
        assert r["run"] == 1 and r["equal_to_headless"], r
        scored = json.loads(rmfc("score", "--json", r["bag"]).stdout)[0]
        assert scored["ise"] == r["ise"]
    assert "2 of 2 agree with their headless twins" in (out / "table.md").read_text()
    again = rmfc("table", *cmd[4:])              # nothing left: nothing flown, the table the same
    assert again.returncode == 0 and "0 flights on the batched core, 0 through ROS" in again.stderr
    assert json.loads((out / "table.json").read_text())["cells"] == t["cells"]


def test_tune_writes_a_gains_file_that_loads_with_its_command_and_options(tmp_path):
    import yaml

    from rmfc_ros.core.control.factory import file_options, load_gains
    out = tmp_path / "indi.yaml"
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "tune", "--controller", "indi", "--generations", "1",
                        "--population", "4", "--workers", "1", "--duration", "2", "--scenarios", "basic", "payload",
                        "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    assert "# command: rmfc tune --controller indi" in text and "robust protocol" in text
    assert yaml.safe_load(text)["options"] == dict(file_options("indi"))
    assert load_gains("indi", out).k_p.shape == (6,)
    # without --out: tuned/indi.yaml, never the shipped config/gains/indi.yaml; an existing
    # file is refused before anything flies
    args = [sys.executable, "-m", "rmfc_ros.cli", "tune", "--controller", "indi", "--generations", "1",
            "--population", "4", "--workers", "1", "--duration", "1"]
    first = subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert first.returncode == 0 and (tmp_path / "tuned" / "indi.yaml").is_file(), first.stderr
    before = (tmp_path / "tuned" / "indi.yaml").read_text()
    again = subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert again.returncode == 2 and "exists: give another --out, or --overwrite" in again.stderr
    assert (tmp_path / "tuned" / "indi.yaml").read_text() == before and "Traceback" not in again.stderr


def test_a_terminated_tune_takes_its_workers_with_it(tmp_path):
    import signal
    import time

    import psutil
    # a generation takes seconds a worker (five scenarios, three seeds): a worker left behind
    # would still be busy when the wait below gives up
    p = subprocess.Popen([sys.executable, "-m", "rmfc_ros.cli", "tune", "--controller", "bs", "--generations", "50",
                          "--population", "8", "--workers", "2", "--scenarios", "basic", "uncertainty", "payload",
                          "noise", "wind", "--seeds", "3", "--out", str(tmp_path / "g.yaml")],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    proc = psutil.Process(p.pid)
    end = time.monotonic() + 60
    while len([c for c in proc.children() if "spawn_main" in " ".join(c.cmdline())]) < 2:
        assert time.monotonic() < end and p.poll() is None
        time.sleep(0.1)
    workers = [c for c in proc.children() if "spawn_main" in " ".join(c.cmdline())]
    time.sleep(1.0)      # let the workers take their first batches
    p.send_signal(signal.SIGTERM)
    assert p.wait(timeout=30) != 0
    gone, alive = psutil.wait_procs(workers, timeout=2)
    assert not alive, [w.pid for w in alive]
    assert not (tmp_path / "g.yaml").exists()


@pytest.mark.wallclock
def test_ctrl_c_while_rmfc_starts_or_flies_is_one_line_and_exit_130(tmp_path):
    """During its imports (numpy, matplotlib, rclpy), its nodes' start or the flight: never
    a traceback, never a flight that flies on. Python raised KeyboardInterrupt inside
    whatever callback the executor's C++ was calling: pybind made it a RuntimeError
    traceback (exit 1), or the flight flew on to exit 0 (seen at 1.5-2.3 s, as the start
    moved with the import times); the spin loop now takes Ctrl-C between spins."""
    for after in (0.3, 0.8, 1.2, 1.5, 1.8, 2.1, 2.4, 3.0):
        p = subprocess.Popen([sys.executable, "-m", "rmfc_ros.cli", "run", "--bag", str(tmp_path / f"bag{after}")],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(after)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
        assert p.returncode == 130 and err.strip().splitlines()[-1] == "rmfc: interrupted", (after, err)
        assert "Traceback" not in out + err, (after, err)


def test_a_yaml_mistake_is_one_line_naming_its_line_and_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("m: 0.4\n  Ix: [1\n")
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "run", "--headless", "--vehicle", str(bad)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and p.stderr.splitlines() == [
        f"rmfc: error: vehicle file {bad} is not valid YAML at line 2, column 5: mapping values are not allowed here"]


def test_rmfc_list_into_a_pipe_whose_reader_left_ends_quietly():
    """`rmfc list | head -1`: the reader leaves after one line; rmfc printed a
    BrokenPipeError traceback. Now it ends at once, exit 141 (128 + SIGPIPE), saying nothing."""
    p = subprocess.Popen([sys.executable, "-m", "rmfc_ros.cli", "list"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    p.stdout.close()                        # the reader is gone before rmfc writes
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 141 and err == "", err
