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
"""A flight's nodes a process each, started through their console scripts (what `ros2 run
rmfc_ros <node>` starts), each spinning its own executor (`rmfc run --processes`)."""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from rmfc_ros.core.flight import Flight
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import PARENT_PID, Terminated, default_environment
from rmfc_ros.ros.lifetime import executor_kind
from rmfc_ros.stack.nodes import NODES
from rmfc_ros.stack.params import node_params, ros_args

try:
    from ament_index_python.packages import get_package_prefix
except ImportError:      # no ament index: not a ROS install, the console scripts are beside Python
    get_package_prefix = None

SHUTDOWN_TIMEOUT = 5.0   # [s] from SIGINT to every node gone; then SIGKILL
PLANT_END_WAIT = 2.0     # [s] a signalled plant gets to put "interrupted" in the bag before the recorder closes it


def node_executable(name: str) -> str:
    """The console script of a node, where `ros2 run rmfc_ros <name>` finds it: lib/rmfc_ros
    of the package's prefix (a colcon install, on AMENT_PREFIX_PATH), else beside this
    Python (pip), else on PATH."""
    candidates = []
    if get_package_prefix is not None:
        try:
            candidates.append(Path(get_package_prefix("rmfc_ros")) / "lib" / "rmfc_ros" / name)
        except (LookupError, ValueError, OSError):   # not a colcon install
            pass
    candidates.append(Path(sys.executable).parent / name)
    for c in candidates:
        if os.access(c, os.X_OK):
            return str(c)
    found = shutil.which(name)
    if not found:
        raise ConfigError(f"cannot find the {name} executable (looked in {', '.join(map(str, candidates))} "
                          "and on PATH): install the package (pip install -e . or colcon build)")
    return found


def run_processes(flight: Flight, bag: str | Path, wall_timeout: float = 600.0, executor: str | None = None,
                  plant_params: dict | None = None, procs: dict | None = None, params_files: tuple = ()) -> dict:
    """Fly `flight` with each node its own OS process (executor: `executor`, else
    $RMFC_EXECUTOR). The plant exits at the end of the flight and leaves its wall-clock
    record (PlantNode.timing) in <bag>.logs/; the others are then stopped with SIGINT (the
    recorder closes its bag). plant_params: extra plant parameters; procs: filled with
    {node name: Popen} as they start (a fault test signals them)."""
    default_environment()
    env = dict(os.environ)
    env["RMFC_EXECUTOR"] = executor_kind(executor)
    specs = node_params(flight, bag)
    logs = Path(str(bag) + ".logs")
    logs.mkdir(parents=True, exist_ok=True)
    timing_file = logs / "plant_timing.json"
    timing_file.unlink(missing_ok=True)   # never read an earlier run's record
    specs[-1][1]["timing_file"] = str(timing_file)
    specs[-1][1].update(plant_params or {})
    procs = {} if procs is None else procs
    # a node whose parent dies (kill -9 of rmfc) gets SIGTERM from the kernel (run_node)
    env[PARENT_PID] = str(os.getpid())
    t0 = time.monotonic()
    signum = signal.SIGINT
    try:
        for name, params in specs:
            with open(logs / f"{name}.log", "wb") as log:
                procs[name] = subprocess.Popen([node_executable(name), *ros_args(params, params_files)], env=env,
                                               stdout=log, stderr=subprocess.STDOUT)
        rc = _wait_for_plant(procs, t0, wall_timeout)
        return _result(procs, rc, logs, timing_file, time.monotonic() - t0)
    except KeyboardInterrupt as e:      # Ctrl-C or SIGTERM (Terminated): the nodes get the same signal
        signum = signal.SIGTERM if isinstance(e, Terminated) else signal.SIGINT
        raise
    finally:
        stop_processes(procs, first=signum)


def _wait_for_plant(procs: dict, t0: float, wall_timeout: float) -> int | None:
    """The plant's exit status, or None: it outlived wall_timeout, a node refused a
    parameter (exit 2: no flight), or a process of the user's (an external controller,
    not a node of NODES) exited and the plant did not end within PLANT_END_WAIT s of it
    (before the start, it would wait its start_timeout). The plant decides how the run
    ends: a node of ours that dies (a lost controller) is the plant's to handle, and it
    never hangs (plant_node)."""
    plant, outside_gone = procs["plant_node"], None
    while time.monotonic() - t0 < wall_timeout:
        rc = plant.poll()
        if rc is not None or any(p.poll() == 2 for p in procs.values()):
            return rc
        if outside_gone is None and any(n not in NODES and p.poll() is not None for n, p in procs.items()):
            outside_gone = time.monotonic()
        if outside_gone is not None and time.monotonic() - outside_gone > PLANT_END_WAIT:
            return None
        time.sleep(0.05)
    return None


def _result(procs: dict, rc: int | None, logs: Path, timing_file: Path, wall: float) -> dict:
    dead = [n for n, p in procs.items() if n != "plant_node" and p.poll() is not None]
    if rc is None or (rc != 0 and not timing_file.exists()):
        failed = "plant_node" if rc is not None or not dead else dead[0]
        tail = (logs / f"{failed}.log").read_text(errors="replace").strip().splitlines()[-1:]
        return {"done": False, "failed": failed, "error": " ".join(tail) or "no exit within the wall timeout",
                "wall_s": wall, "plant_rc": rc, "dead": dead}
    time.sleep(0.5)   # the recorder takes the last command and disturbance
    timing = json.loads(timing_file.read_text()) if timing_file.exists() else {}
    return {**timing, "done": rc == 0 and not dead, "plant_rc": rc, "dead": dead, "wall_s": wall,
            "rtf": timing.get("duration", 0.0) / wall, "step_wall_s": timing.get("stepping_s"),
            "error": timing.get("failed"), "failed": "plant_node" if rc else None,
            "publish_times": timing.get("publish_times", []), "latencies": timing.get("latencies", []),
            "late_commands": timing.get("late_commands", 0)}


def stop_processes(procs: dict, timeout: float = SHUTDOWN_TIMEOUT, first=signal.SIGINT) -> list[str]:
    """`first` (SIGINT) to every node still running, SIGKILL to any that has not exited
    `timeout` s later (saying which on stderr); returns the names of the killed ones. The
    plant first: it ends the run as interrupted while the recorder still takes its status."""
    end = time.monotonic() + timeout
    plant = procs.get("plant_node")
    if plant is not None and plant.poll() is None:
        plant.send_signal(first)
        try:
            plant.wait(timeout=min(PLANT_END_WAIT, timeout))
        except subprocess.TimeoutExpired:
            pass
    for p in procs.values():
        if p.poll() is None:
            p.send_signal(first)
    killed = []
    for name, p in procs.items():
        try:
            p.wait(timeout=max(0.0, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            print(f"rmfc: {name} did not exit within {timeout:g} s of SIGINT: killed", file=sys.stderr)
            p.kill()
            p.wait()
            killed.append(name)
    return killed
