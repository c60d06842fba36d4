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
"""The ament route: colcon builds the package, and `ros2 run`'s lookup finds every node."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
EXECUTABLES = ["plant_node", "trajectory_node", "estimator_node", "controller_node", "recorder_node", "viz_node",
               "rmfc"]


@pytest.fixture(scope="module")
def install(colcon_install):
    return colcon_install[0]


def _env(install):
    """Only the install tree on the paths: what it needs, not what this venv has."""
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = str(install / "rmfc_ros")
    site = next((install / "rmfc_ros" / "lib").glob("python3*/site-packages"))
    env["PYTHONPATH"] = str(site)
    return env


def test_ros2_run_lookup_finds_every_executable(install):
    # what `ros2 run rmfc_ros <exe>` does: ament index prefix + lib/<package>/<exe>
    code = ("from ament_index_python.packages import get_package_prefix; import os, sys; "
            "p = os.path.join(get_package_prefix('rmfc_ros'), 'lib', 'rmfc_ros'); "
            f"missing = [e for e in {EXECUTABLES!r} if not os.access(os.path.join(p, e), os.X_OK)]; "
            "print(p); sys.exit(1 if missing else 0)")
    p = subprocess.run([sys.executable, "-c", code], env=_env(install), capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert Path(p.stdout.strip()) == install / "rmfc_ros" / "lib" / "rmfc_ros"
    share = install / "rmfc_ros" / "share"
    assert (share / "ament_index" / "resource_index" / "packages" / "rmfc_ros").exists()
    assert (share / "rmfc_ros" / "config" / "scenarios" / "wind.yaml").exists()


def test_the_install_holds_every_config_file(install):
    """What `ros2 run` and `ros2 launch` read is share/rmfc_ros/config: every file of the
    source's config/, the gains tuned per vehicle and the published ones included (they
    were missing, and an installed RotorPy flight flew the default gains, not its own)."""
    src = REPO / "config"
    dst = install / "rmfc_ros" / "share" / "rmfc_ros" / "config"
    files = {str(p.relative_to(src)) for p in src.rglob("*") if p.is_file()}
    assert {str(p.relative_to(dst)) for p in dst.rglob("*") if p.is_file()} == files
    assert "gains/robust-rotorpy-crazyflie/se3.yaml" in files and "gains/published/ardrone/rmfc.yaml" in files


def test_installed_command_runs_from_the_install_tree(install):
    exe = install / "rmfc_ros" / "lib" / "rmfc_ros" / "rmfc"
    env = _env(install)
    p = subprocess.run([str(exe), "run", "--headless", "--scenario", "wind", "--controller", "bs"],
                       env=env, cwd=install, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    from rmfc_ros.core.control.factory import ControlOptions
    from rmfc_ros.core.scenario import load_scenario
    from rmfc_ros.experiments.closed_loop import simulate
    expected = simulate(load_scenario("wind"), ControlOptions(controller="bs")).ise()
    assert f"ISE={expected:.6f}" in p.stdout   # the installed copy flies what the source tree flies
    where = subprocess.run([sys.executable, "-c", "import rmfc_ros.core.paths as p; print(p.config_dir())"],
                           env=env, cwd=install, capture_output=True, text=True)
    assert str(install) in where.stdout   # scenarios come from share/rmfc_ros/config


def test_rmfc_run_processes_finds_the_nodes_of_the_colcon_install(install):
    """rmfc run --processes starts the executables ros2 run would: lib/rmfc_ros of the
    package's prefix (they are not on PATH in a colcon install)."""
    code = "from rmfc_ros.stack.processes import node_executable as n; print(n('plant_node')); print(n('viz_node'))"
    env = _env(install)
    env["PATH"] = "/usr/bin:/bin"        # nothing of the venv's on PATH
    p = subprocess.run([sys.executable, "-c", code], env=env, cwd=install, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    for line in p.stdout.split():
        assert Path(line).parent == install / "rmfc_ros" / "lib" / "rmfc_ros"
