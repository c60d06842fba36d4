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
import itertools
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

# DDS stays on this machine in every test run; each test session starts at a domain of its
# own, so that concurrent runs (a developer's and CI's) are unlikely to hear each other, and
# each test takes a domain of its own (`domain`, autouse). Under pytest-xdist each worker
# draws from its own share of the domains, so that no two tests running at once share one.
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(60 + os.getpid() % 40))
DOMAINS = 101       # Fast DDS's ports are valid for domains 0-101
_WORKERS = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
_WORKER = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0")[2:] or 0)
_SHARE = DOMAINS // _WORKERS
# the session's own domain (what a module- or session-scoped fixture's nodes use, before a
# test's `domain`) is in this worker's share too: two workers' fixtures met on one domain
os.environ["ROS_DOMAIN_ID"] = str(_WORKER * _SHARE + int(os.environ["ROS_DOMAIN_ID"]) % _SHARE)

REPO = Path(__file__).resolve().parent.parent
ROS2_TOOLS_SETUP = Path(sys.prefix) / "ros2-tools" / "setup.sh"    # ../shared/ros2-tools/install.sh .venv
_domains = itertools.count(1)
_used = {int(os.environ["ROS_DOMAIN_ID"])}       # the domains this session's tests took


def _sourced(script: Path, env: dict | None = None) -> dict:
    """The environment after `. script` (what a user's shell has)."""
    out = subprocess.run(["bash", "-c", f'. "{script}" >/dev/null && env -0'], capture_output=True, check=True,
                         env=dict(env or os.environ)).stdout
    return dict(kv.split("=", 1) for kv in out.decode().split("\0") if "=" in kv)


@pytest.fixture(scope="session")
def ros2_env():
    """The environment with the ROS 2 command line: a system install's (`ros2` on PATH)
    or the one ../shared/ros2-tools/install.sh built into this venv; else the test is
    skipped saying which tool is missing."""
    if ROS2_TOOLS_SETUP.exists():
        env = _sourced(ROS2_TOOLS_SETUP)
    elif shutil.which("ros2"):
        env = dict(os.environ)
    else:
        pytest.skip("ros2cli and launch_ros are missing: run ../shared/ros2-tools/install.sh .venv "
                    "(or source a ROS 2 Jazzy install)")
    return env


@pytest.fixture(scope="session")
def colcon_install(tmp_path_factory, ros2_env):
    """`colcon build` of this package into a temporary workspace; returns (install dir,
    the environment after sourcing its setup.sh)."""
    colcon = shutil.which("colcon", path=ros2_env.get("PATH")) or str(Path(sys.executable).parent / "colcon")
    base = tmp_path_factory.mktemp("colcon")
    p = subprocess.run([colcon, "--log-base", str(base / "log"), "build", "--base-paths", str(REPO),
                        "--packages-select", "rmfc_ros", "--build-base", str(base / "build"),
                        "--install-base", str(base / "install")],
                       cwd=base, capture_output=True, text=True, timeout=600, env=ros2_env)
    assert p.returncode == 0, p.stdout + p.stderr
    env = _sourced(base / "install" / "setup.sh", ros2_env)
    return base / "install", env


@pytest.fixture(autouse=True)
def domain():
    """A ROS_DOMAIN_ID of this test's own (set in os.environ for the nodes and processes it
    starts), so that nothing a test leaves behind talks to the next."""
    base = int(os.environ["ROS_DOMAIN_ID"])
    d = _WORKER * _SHARE + (base + next(_domains)) % _SHARE
    _used.add(d)
    old = os.environ["ROS_DOMAIN_ID"]
    os.environ["ROS_DOMAIN_ID"] = str(d)
    yield d
    os.environ["ROS_DOMAIN_ID"] = old


@pytest.fixture
def gains_file_with():
    """write(path, options): config/gains/rmfc.yaml's gains with `options` (None: none) at path."""
    def write(path, options):
        data = yaml.safe_load((REPO / "config" / "gains" / "rmfc.yaml").read_text())
        data.pop("options", None)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(yaml.safe_dump({**data, **({"options": options} if options else {})}))
        return path
    return write


@pytest.fixture(scope="session", autouse=True)
def no_ros2_daemon_left():
    """`ros2 topic`, `ros2 param`, ... start a daemon per domain that outlives the run: at
    the end the session stops those on the domains its tests took."""
    yield
    import psutil
    for p in psutil.process_iter(["cmdline"]):
        cmd = p.info["cmdline"] or []
        if "ros2cli.daemon.daemonize" in " ".join(cmd) and "--ros-domain-id" in cmd:
            i = cmd.index("--ros-domain-id")
            if i + 1 < len(cmd) and cmd[i + 1].isdigit() and int(cmd[i + 1]) in _used:
                p.terminate()


def pytest_addoption(parser):
    parser.addoption("--piece", action="append", default=[], metavar="NAME",
                     help="only the parametrized cases that take this registered piece (a law, vehicle, trajectory "
                     "or disturbance key), and every test that takes none: with -m contract, what a new piece must "
                     "pass (repeatable)")


def pytest_collection_modifyitems(config, items):
    """--piece: keep a parametrized test only where one of its parameters is a piece named."""
    pieces = set(config.getoption("piece"))
    if not pieces:
        return
    keep, drop = [], []
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", None)
        (keep if params is None or pieces & {str(v) for v in params.values()} else drop).append(item)
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = keep
