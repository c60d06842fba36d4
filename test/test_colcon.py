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


def test_installed_command_runs_from_the_install_tree(install):
    exe = install / "rmfc_ros" / "lib" / "rmfc_ros" / "rmfc"
    env = _env(install)
    p = subprocess.run([str(exe), "run", "--headless", "--scenario", "wind", "--controller", "bs"],
                       env=env, cwd=install, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    from rmfc_ros.core.control.factory import ControlOptions
    from rmfc_ros.experiments.closed_loop import simulate
    from rmfc_ros.core.scenario import load_scenario
    expected = simulate(load_scenario("wind"), ControlOptions(controller="bs")).ise()
    assert f"ISE={expected:.6f}" in p.stdout   # the installed copy flies what the source tree flies
    where = subprocess.run([sys.executable, "-c", "import rmfc_ros.core.paths as p; print(p.config_dir())"],
                           env=env, cwd=install, capture_output=True, text=True)
    assert str(install) in where.stdout   # scenarios come from share/rmfc_ros/config
