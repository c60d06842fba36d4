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
"""The package as it installs: what the nodes need against what the experiment tools
need (rmfc_ros/stack/dependencies.py), mirrored in setup.py and package.xml, and a flight
through the node processes on a Python that has none of the experiments extra."""
import os
import runpy
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

from rmfc_ros.stack import dependencies as D

REPO = Path(__file__).resolve().parent.parent

BLOCKER = '''
import importlib.abc, os, sys
BLOCKED = set(os.environ["RMFC_TEST_BLOCK"].split(","))
class Blocked(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, Blocked())
'''


def test_package_xml_names_the_core_keys_always_and_the_experiments_under_their_condition():
    deps = ET.parse(REPO / "package.xml").getroot().findall("exec_depend")
    python = {d.text: d.get("condition") for d in deps if d.text.startswith("python3-")}
    assert python == {**{d.rosdep: None for d in D.CORE}, **{d.rosdep: D.EXPERIMENTS_CONDITION for d in D.EXPERIMENTS}}
    custom = yaml.safe_load((REPO / "rosdep" / "rmfc_ros.yaml").read_text())
    tests = {d.text for d in ET.parse(REPO / "package.xml").getroot().findall("test_depend")}
    assert {k for k in [*python, *tests] if k.endswith("-pip")} <= set(custom)


def test_setup_py_installs_the_core_and_offers_the_experiments_as_an_extra(monkeypatch):
    seen = {}
    import setuptools
    monkeypatch.setattr(setuptools, "setup", lambda **kw: seen.update(kw))
    monkeypatch.chdir(REPO)
    runpy.run_path(str(REPO / "setup.py"))
    assert set(seen["install_requires"]) == {"setuptools", *D.pip_names(D.CORE)}
    assert seen["extras_require"]["experiments"] == D.pip_names(D.EXPERIMENTS)


def test_the_nodes_fly_and_score_without_the_experiments_extra_and_its_tools_say_what_is_missing(tmp_path):
    """Every experiment module unimportable in this process and in every node process it
    starts: a flight through the six node processes records, scores; `rmfc plot` is one line."""
    (tmp_path / "site").mkdir()
    (tmp_path / "site" / "sitecustomize.py").write_text(BLOCKER)
    env = {**os.environ, "RMFC_TEST_BLOCK": ",".join(d.module for d in D.EXPERIMENTS),
           "PYTHONPATH": os.pathsep.join([str(tmp_path / "site"), os.environ.get("PYTHONPATH", "")])}

    def rmfc(*args):
        return subprocess.run([sys.executable, "-m", "rmfc_ros.cli", *args], capture_output=True, text=True,
                              timeout=300, env=env)
    bag = tmp_path / "bag"
    p = rmfc("run", "--processes", "--duration", "1", "--bag", str(bag))
    assert p.returncode == 0, p.stderr[-3000:]
    s = rmfc("score", str(bag))
    assert s.returncode == 0 and "ISE=" in s.stdout and "(101 samples" in s.stdout, s.stdout + s.stderr
    for cmd in (["plot", str(bag), "--out", str(tmp_path / "plots")], ["table", "--out", str(tmp_path / "t")]):
        q = rmfc(*cmd)
        assert q.returncode == 2 and "Traceback" not in q.stderr, q.stderr
        assert q.stderr.strip() == (f"rmfc: error: rmfc {cmd[0]} needs matplotlib, tqdm, deap, distributed, pyarrow, "
                                    "rotorpy: pip install 'rmfc_ros[experiments]' (the nodes and rmfc "
                                    "run/score/replay/list do not)")
    assert not (tmp_path / "plots").exists() and not (tmp_path / "t").exists()
    q = rmfc("run", "--plant", "rotorpy", "--headless")          # the second plant is the extra's
    assert q.returncode == 2 and q.stderr.strip() == "rmfc: error: vehicle rotorpy:crazyflie needs the rotorpy " \
        "package: pip install 'rmfc_ros[experiments]'", q.stderr
