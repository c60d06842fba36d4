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
"""Extension is one file (docs/extending.md): in a copy of the tree, a new law (with its
gains YAML), trajectory, vehicle and disturbance, each its own file made from its
template, pass the contract tests that fly them and fly on every route (headless, the
ROS nodes, rmfc table, rmfc tune), with no other file of the tree edited."""
import hashlib
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "docs" / "templates"
NEW = ("mylaw", "sway", "myquad", "shove")      # the law, trajectory, vehicle and disturbance key added
JUNK = shutil.ignore_patterns(".git", ".venv", "build", "install", "log", "__pycache__", "*.egg-info",
                              ".pytest_cache", ".ruff_cache")

# What the new pieces' default gains lose, measured as a contributor would (the contract
# test's failure message lists them): the law's in its gains file, the vehicle's in its own.
MYLAW_LOSES = {"ardrone": {"payload100": "twice the flying mass"},
               "myquad": {"payload100": "twice the flying mass"},
               "crazyflie": {c: "AR.Drone gains on the 72 ms motor lag" for c in
                             ("inertia_over", "light", "payload100", "gusty", "wind2", "step+delay")},
               "f450": {c: "AR.Drone gains on the 50 ms motor lag" for c in ("payload100", "gusty", "step+delay")}}
MYQUAD_LOSES = {"bs": ["noise5"], "ibs": ["noise5"], "indi": ["noise5"], "mfc": ["gusty", "noise3", "noise5"],
                "rmfc": ["gusty", "noise3", "noise5"], "se3": ["noise5"]}


def _renamed(template: str, *pairs) -> str:
    text = (TEMPLATES / template).read_text()
    for old, new in pairs:
        text = text.replace(old, new)
    return text


def new_pieces() -> dict:
    """{path in the tree: text} of the four pieces, each from its template."""
    gains = {"mylaw": {"kp": [6.0, 6.0, 8.0, 150.0, 150.0, 40.0], "kd": [4.0, 4.0, 5.0, 22.0, 22.0, 10.0]},
             "options": {"command_filter_wn": 60.0}, "loses": MYLAW_LOSES}
    vehicle = (TEMPLATES / "vehicle_template.yaml").read_text() + yaml.safe_dump(
        {"loses": {law: {c: "the template's numbers on AR.Drone gains" for c in cases}
                   for law, cases in MYQUAD_LOSES.items()}})
    return {
        "rmfc_ros/core/control/laws/mylaw.py": _renamed(
            "controller_template.py", ('"template", "Template"', '"mylaw", "MyLaw"'),
            ('name = "template"', 'name = "mylaw"')),
        "config/gains/mylaw.yaml": yaml.safe_dump(gains, sort_keys=False),
        "rmfc_ros/core/trajectories/sway.py": _renamed(
            "trajectory_template.py", ("BobTrajectory", "SwayTrajectory"), ('KIND = "bob"', 'KIND = "sway"'),
            ('"bob.', '"sway.')),
        "config/vehicles/myquad.yaml": vehicle,
        "rmfc_ros/core/disturbances/shove.py": _renamed(
            "disturbance_template.py", ("class Push", "class Shove"), ('"push', '"shove'), ('-> "Push"', '-> "Shove"')),
    }


def _digest(tree: Path) -> dict:
    return {str(p.relative_to(tree)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(tree.rglob("*")) if p.is_file() and "__pycache__" not in p.parts}


def test_a_new_law_trajectory_vehicle_and_disturbance_are_each_one_file(tmp_path):
    tree = tmp_path / "tree"
    shutil.copytree(ROOT, tree, ignore=JUNK)
    for rel, text in new_pieces().items():
        (tree / rel).write_text(text)
    before = _digest(tree)
    scenario = tmp_path / "shoved.yaml"        # a user's scenario, outside the tree
    scenario.write_text("name: shoved\nshove: {force: 0.5, t_start: 2.0, t_end: 4.0}\n")
    # the copy's own pytest, without the options colcon hands this one (-q, -n, --durations)
    env = {**{k: v for k, v in os.environ.items() if not k.startswith("PYTEST_")}, "PYTHONPATH": str(tree)}

    def run(*args, timeout=600):
        p = subprocess.run([sys.executable, *args], cwd=tree, env=env, capture_output=True, text=True,
                           timeout=timeout)
        assert p.returncode == 0, f"{args}:\n{p.stdout[-4000:]}\n{p.stderr[-3000:]}"
        return p.stdout

    listed = run("-m", "rmfc_ros.cli", "list")
    assert all(re.search(rf"^\s+{n}\b", listed, re.M) for n in NEW), listed
    # the contract tests that fly the new pieces (each law x vehicle x trajectory x
    # disturbance case), and the generated files and README checks
    out = run("-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "contract", *(f"--piece={n}" for n in NEW),
              "test", timeout=1200)
    assert re.search(r"(\d+) passed", out) and int(re.search(r"(\d+) passed", out)[1]) > 100, out[-2000:]
    flight = ["--controller", "mylaw", "--vehicle", "myquad", "--trajectory", "sway", "--scenario", str(scenario),
              "--duration", "6"]
    headless = run("-m", "rmfc_ros.cli", "run", "--headless", *flight)
    ros = run("-m", "rmfc_ros.cli", "run", *flight, "--no-viz", "--bag", str(tmp_path / "bag"))
    for line in (headless, ros):
        assert "controller=mylaw vehicle=myquad trajectory=sway" in line and f"scenario={scenario} " in line, line
    # lockstep through the nodes flies the headless samples: the same scores
    assert re.findall(r"IS(?:E|CI)=\S+", ros) == re.findall(r"IS(?:E|CI)=\S+", headless), (headless, ros)
    run("-m", "rmfc_ros.cli", "table", "--headless", "--runs", "2", "--controllers", "mylaw", "bs",
        "--scenarios", "basic", "--vehicle", "myquad", "--trajectory", "sway", "--duration", "6",
        "--out", str(tmp_path / "table"))
    assert "MyLaw" in "".join(p.read_text(errors="replace") for p in (tmp_path / "table").rglob("*.md"))
    run("-m", "rmfc_ros.cli", "tune", "--controller", "mylaw", "--vehicle", "myquad", "--generations", "1",
        "--population", "4", "--workers", "1", "--duration", "4", "--scenarios", "basic",
        "--out", str(tmp_path / "tuned.yaml"))
    assert set(yaml.safe_load((tmp_path / "tuned.yaml").read_text())["mylaw"]) >= {"kp", "kd"}
    assert _digest(tree) == before          # nothing in the tree was edited or written


def test_a_broken_plug_in_file_stops_rmfc_in_one_line_naming_it(tmp_path):
    """A law file that does not parse, a trajectory without sample(t), a vehicle file short
    of keys, a scenario with a misspelt key: `rmfc list` says which file and what is
    wrong, exit 2 (the first two printed a traceback from rmfc's imports)."""
    tree = tmp_path / "tree"
    shutil.copytree(ROOT, tree, ignore=JUNK)
    env = {**os.environ, "PYTHONPATH": str(tree)}
    cases = {"rmfc_ros/core/control/laws/mylaw.py": ("def f(:\n", "mylaw.py:1: cannot be imported: SyntaxError"),
             "rmfc_ros/core/trajectories/sway.py": (
                 _renamed("trajectory_template.py", ('KIND = "bob"', 'KIND = "sway"'), ("def sample", "def smple")),
                 "sway.py: trajectory BobTrajectory (KIND 'sway') does not implement sample(t)"),
             "config/vehicles/myquad.yaml": ("m: 0.5\nIx: 0.01\n", "myquad.yaml: missing keys ['Iy', 'Iz'"),
             "config/scenarios/shoved.yaml": ("name: shoved\nshvoe: {}\n", "shoved.yaml: unknown key 'shvoe'")}
    for rel, (text, says) in cases.items():
        (tree / rel).write_text(text)
        p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "list"], cwd=tree, env=env, capture_output=True,
                           text=True, timeout=120)
        (tree / rel).unlink()
        lines = p.stderr.strip().splitlines()
        assert p.returncode == 2 and len(lines) == 1 and lines[0].startswith("rmfc: error: ") and says in lines[0], \
            p.stderr
