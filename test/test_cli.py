"""The `rmfc` command as a user runs it: output, files and errors."""
import json
import subprocess
import sys


def rmfc(*args, **kw):
    return subprocess.run([sys.executable, "-m", "rmfc_ros.cli", *args], capture_output=True,
                          text=True, timeout=300, **kw)


def test_run_headless_prints_ise_and_isci():
    p = rmfc("run", "--headless", "--scenario", "basic", "--controller", "bs")
    assert p.returncode == 0, p.stderr
    assert "ISE=" in p.stdout and "ISCI=" in p.stdout


def test_unknown_scenario_is_a_clear_error():
    p = rmfc("run", "--headless", "--scenario", "windy")
    assert p.returncode == 2
    assert "unknown scenario 'windy'" in p.stderr and "Traceback" not in p.stderr


def test_bad_gains_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "g.yaml"
    bad.write_text("rmfc:\n  K_ES: [1, 2, 3]\n")
    p = rmfc("run", "--headless", "--gains", str(bad))
    assert p.returncode == 2 and "K_ES must have 6 entries" in p.stderr


def test_table_writes_json_and_markdown(tmp_path):
    p = rmfc("table", "--headless", "--out", str(tmp_path), "--seeds", "2", "--no-variants")
    assert p.returncode == 0, p.stderr
    runs = json.loads((tmp_path / "table.json").read_text())["runs"]
    keys = {(r["scenario"], r["controller"]) for r in runs}
    assert {(s, c) for s in ("basic", "uncertainty", "payload", "noise", "wind")
            for c in ("bs", "mfc", "rmfc")} <= keys
    for r in runs:
        assert {"scenario", "controller", "ise", "isci", "paper_ise", "paper_isci"} <= set(r)
    noise = [r for r in runs if r["scenario"] == "noise" and r["controller"] == "rmfc"][0]
    assert len(noise["runs"]) == 2 and noise["ise_std"] >= 0
    md = (tmp_path / "table.md").read_text()
    assert "| basic | R-MFC |" in md and "0.0425" in md


def test_ros_table_values_equal_rmfc_score_on_its_bags(tmp_path):
    out = tmp_path / "t"
    p = rmfc("table", "--out", str(out), "--scenarios", "payload", "--controllers", "bs", "rmfc",
             "--no-variants", "--workers", "2")
    assert p.returncode == 0, p.stderr
    runs = json.loads((out / "table.json").read_text())["runs"]
    assert len(runs) == 2
    for r in runs:
        s = rmfc("score", "--json", r["bag"])
        assert s.returncode == 0, s.stderr
        scored = json.loads(s.stdout)[0]
        assert scored["ise"] == r["ise"] and scored["isci"] == r["isci"]
        assert r["paper_ise"] is not None and r["ise_ratio"] == r["ise"] / r["paper_ise"]
    for png in ("figure3_errors.png", "figure4_inputs.png", "path_xy.png", "disturbance_R-MFC.png"):
        assert (out / "plots" / "payload" / png).exists()
    assert "| payload | R-MFC |" in (out / "table.md").read_text()
    again = rmfc("table", "--out", str(out), "--scenarios", "payload")
    assert again.returncode == 2 and "already holds bags" in again.stderr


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
