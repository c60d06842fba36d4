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
"""All five nodes in one process on one executor, lockstep, recorded (rmfc run)."""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import rclpy
from rclpy.parameter import Parameter

from rmfc_ros.core.control.factory import controller_spec
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, load_vehicle
from rmfc_ros.ros.nodes.controller_node import ControllerNode
from rmfc_ros.ros.nodes.estimator_node import EstimatorNode
from rmfc_ros.ros.node_common import (CLOCK_RELIABILITY_PARAMETER, close_nodes, default_environment,
                                      executor_kind, make_executor, startup_objects_frozen)
from rmfc_ros.ros.nodes.recorder_node import RecorderNode
from rmfc_ros.ros.nodes.trajectory_node import TrajectoryNode
from rmfc_ros.ros.nodes.viz_node import VizNode
from sim_node.plant_node import PlantNode


def _params(d: dict) -> list[Parameter]:
    return [Parameter(k, value=v) for k, v in d.items()]


def node_params(bag, scenario: str, controller: str, options: dict | None, gains_file: str,
                duration: float | None, noise_seed: int, mode: str = "lockstep",
                vehicle: str = DEFAULT_VEHICLE, trajectory: str = DEFAULT_TRAJECTORY, viz: bool = True,
                frame_prefix: str = "", fleet: dict | None = None) -> list[tuple[str, dict]]:
    """(node name, parameters) of every node of a run, in start order (the plant last).
    Every way to fly a run -- one process, a process per node, `ros2 launch` -- starts
    exactly these. duration None: the trajectory's. viz: with viz_node (TF, paths,
    markers). frame_prefix: the vehicle's frame ids' prefix (a fleet's uav1/). fleet: the
    plant's `clock` and `fleet` parameters in a fleet (plant_node)."""
    frames = {"frame_prefix": frame_prefix} if frame_prefix else {}
    ctrl = {"controller": controller, "scenario": scenario, "gains_file": gains_file,
            "vehicle": vehicle, **(options or {}), **frames}
    sim = {"use_sim_time": True, **frames}
    # a realtime plant's /clock is best effort (plant_node), and so is what takes it
    clock = {CLOCK_RELIABILITY_PARAMETER: "best_effort"} if mode == "realtime" else {}
    nodes = [("recorder_node", {"bag": str(bag), **clock}),
             ("trajectory_node", {"trajectory": trajectory, **sim, **clock}),
             ("controller_node", {**ctrl, **sim})]
    if viz:
        nodes.insert(1, ("viz_node", {**sim, "arm": load_vehicle(vehicle).arm or 0.18}))
    estimated = bool(controller_spec(controller).estimator_modes)
    if estimated:
        nodes.append(("estimator_node", {**ctrl, **sim}))
    nodes.append(("plant_node", {"scenario": scenario, "vehicle": vehicle, "trajectory": trajectory, **frames,
                                 "duration": float(duration or 0.0), "noise_seed": noise_seed,
                                 "mode": mode, "wait_for_recorder": True,
                                 "wait_for_nodes": ",".join(name for name, _ in nodes if name != "viz_node"),
                                 # odom subscribers: recorder, controller and the estimator if any
                                 "wait_for_subscribers": 3 if estimated else 2, **(fleet or {})}))
    return nodes


NODE_CLASSES = {"plant_node": PlantNode, "recorder_node": RecorderNode, "trajectory_node": TrajectoryNode,
                "controller_node": ControllerNode, "estimator_node": EstimatorNode, "viz_node": VizNode}


def run_stack(bag: str | Path, scenario: str = "basic", controller: str = "rmfc",
              options: dict | None = None, gains_file: str = "", duration: float | None = None,
              noise_seed: int = -1, wall_timeout: float = 600.0, start_timeout: float = 20.0,
              mode: str = "lockstep", executor: str | None = None, vehicle: str = DEFAULT_VEHICLE,
              trajectory: str = DEFAULT_TRAJECTORY, params_files: tuple = (), viz: bool = True) -> dict:
    """Fly one run through the ROS nodes on one executor (node_common.make_executor),
    recording to `bag`. params_files: ROS params files every node reads (keyed /**),
    under the run's own parameters. Returns counters; `done` is False if the nodes never
    connected (start_timeout) or the run outlived wall_timeout -- never a hang."""
    default_environment()
    executor = executor_kind(executor)   # a bad choice fails before any node or bag exists
    file_args = _params_file_args(params_files)
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=file_args)
    nodes, ex = [], None
    try:
        # Created plant first, recorder last: DDS hands a message to its readers in the
        # order they were created, and the one executor runs their callbacks in that order,
        # so the plant takes cmd_wrench before the estimator and recorder do (measured in
        # 15 s realtime runs: odom->cmd_wrench latency p50 1.80 -> 1.66 ms, p99 2.42 -> 2.29 ms).
        for name, params in reversed(node_params(bag, scenario, controller, options, gains_file,
                                                 duration, noise_seed, mode, vehicle, trajectory, viz)):
            nodes.append(NODE_CLASSES[name](context=ctx, parameter_overrides=_params(params)))
        plant, recorder = nodes[0], nodes[-1]
        ex = make_executor(ctx, executor)
        for n in nodes:
            ex.add_node(n)
        t0 = time.monotonic()
        n_cmd = plant.n_steps + 1
        last_topic = recorder.get_namespace().rstrip("/") + "/ground_truth/cmd_wrench"
        with startup_objects_frozen():
            while time.monotonic() - t0 < wall_timeout:
                ex.spin_once(timeout_sec=0.1)
                if not plant.started and time.monotonic() - t0 > start_timeout:
                    break
                if plant.done and (plant.failed or mode == "realtime" or recorder.write_error
                                   or recorder.count(last_topic) >= n_cmd):
                    break
        # let the recorder take what is still queued (ground_truth/disturbance of the end)
        end = time.monotonic() + 0.2
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.02)
        wall = time.monotonic() - t0
        timing = plant.timing()
        return {**timing, "done": plant.done and not plant.failed, "failed": "plant_node" if plant.failed else None,
                "error": plant.failed, "wall_s": wall, "rtf": plant.duration / wall,
                "step_wall_s": plant.stepping_time(),
                "counts": dict(recorder.writer.counts), "recorder": recorder.summary(),
                "publish_times": list(plant.publish_times), "latencies": list(plant.latencies)}
    finally:
        close_nodes(ex, nodes, ctx)


def _params_file_args(files) -> list[str]:
    """--ros-args --params-file F ... for existing files; a missing one is a ConfigError."""
    from rmfc_ros.core.validation import ConfigError
    out = ["--ros-args"]
    for f in files:
        if not Path(f).is_file():
            raise ConfigError(f"params file {f} does not exist")
        out += ["--params-file", str(f)]
    return out


def _ros_args(params: dict, files=()) -> list[str]:
    out = _params_file_args(files)
    for k, v in params.items():
        if v == "":
            continue   # an empty string is the node's default anyway
        v = str(v).lower() if isinstance(v, bool) else repr(v) if isinstance(v, float) else str(v)
        out += ["-p", f"{k}:={v}"]
    return out


def node_executable(name: str) -> str:
    """The console script of a node, where `ros2 run rmfc_ros <name>` finds it: lib/rmfc_ros
    of the package's prefix (a colcon install, on AMENT_PREFIX_PATH), else beside this
    Python (pip), else on PATH."""
    from rmfc_ros.core.validation import ConfigError
    try:
        from ament_index_python.packages import get_package_prefix
        candidates = [Path(get_package_prefix("rmfc_ros")) / "lib" / "rmfc_ros" / name]
    except (ImportError, LookupError, ValueError, OSError):   # no ament index: not a colcon install
        candidates = []
    candidates.append(Path(sys.executable).parent / name)
    for c in candidates:
        if os.access(c, os.X_OK):
            return str(c)
    found = shutil.which(name)
    if not found:
        raise ConfigError(f"cannot find the {name} executable (looked in {', '.join(map(str, candidates))} "
                          "and on PATH): install the package (pip install -e . or colcon build)")
    return found


def run_processes(bag: str | Path, scenario: str = "basic", controller: str = "rmfc",
                  options: dict | None = None, gains_file: str = "", duration: float | None = None,
                  noise_seed: int = -1, wall_timeout: float = 600.0, mode: str = "lockstep",
                  executor: str | None = None, plant_params: dict | None = None,
                  procs: dict | None = None, vehicle: str = DEFAULT_VEHICLE,
                  trajectory: str = DEFAULT_TRAJECTORY, params_files: tuple = (), viz: bool = True) -> dict:
    """The same run with each node its own OS process, started through its console script
    (what `ros2 run rmfc_ros <node>` starts), each spinning its own executor (`executor`,
    else $RMFC_EXECUTOR). The plant exits at the end of the flight and leaves its wall-clock
    record (PlantNode.timing) in <bag>.logs/; the others are then stopped with SIGINT (the
    recorder closes its bag). plant_params: extra plant parameters; procs: filled with
    {node name: Popen} as they start (a fault test signals them)."""
    default_environment()
    env = dict(os.environ)
    env["RMFC_EXECUTOR"] = executor_kind(executor)
    specs = node_params(bag, scenario, controller, options, gains_file, duration, noise_seed, mode,
                        vehicle, trajectory, viz)
    logs = Path(str(bag) + ".logs")
    logs.mkdir(parents=True, exist_ok=True)
    timing_file = logs / "plant_timing.json"
    timing_file.unlink(missing_ok=True)   # never read an earlier run's record
    specs[-1][1]["timing_file"] = str(timing_file)
    specs[-1][1].update(plant_params or {})
    procs = {} if procs is None else procs
    t0 = time.monotonic()
    try:
        for name, params in specs:
            with open(logs / f"{name}.log", "wb") as log:
                procs[name] = subprocess.Popen([node_executable(name), *_ros_args(params, params_files)], env=env,
                                               stdout=log, stderr=subprocess.STDOUT)
        plant = procs["plant_node"]
        rc = None
        # the plant decides how the run ends: a node that dies (a lost controller) is
        # the plant's failsafe to handle, and it never hangs (plant_node)
        while time.monotonic() - t0 < wall_timeout:
            rc = plant.poll()
            if rc is not None:
                break
            refused = [n for n, p in procs.items() if p.poll() == 2]   # a bad parameter: no flight
            if refused:
                break
            time.sleep(0.05)
        wall = time.monotonic() - t0
        dead = [n for n, p in procs.items() if n != "plant_node" and p.poll() is not None]
        if rc is None or (rc != 0 and not timing_file.exists()):
            failed = "plant_node" if rc is not None or not dead else dead[0]
            tail = (logs / f"{failed}.log").read_text(errors="replace").strip().splitlines()[-1:]
            return {"done": False, "failed": failed, "error": " ".join(tail) or "no exit within the wall timeout",
                    "wall_s": wall, "plant_rc": rc, "dead": dead}
        time.sleep(0.5)   # the recorder takes the last command and disturbance
        timing = json.loads(timing_file.read_text()) if timing_file.exists() else {}
        return {**timing, "done": rc == 0 and not dead, "plant_rc": rc, "dead": dead, "wall_s": wall,
                "rtf": timing.get("duration", 0.0) / wall,
                "step_wall_s": timing.get("stepping_s"), "error": timing.get("failed"),
                "failed": "plant_node" if rc else None,
                "publish_times": timing.get("publish_times", []), "latencies": timing.get("latencies", []),
                "late_commands": timing.get("late_commands", 0)}
    finally:
        stop_processes(procs)


SHUTDOWN_TIMEOUT = 5.0   # [s] from SIGINT to every node gone; then SIGKILL


def stop_processes(procs: dict, timeout: float = SHUTDOWN_TIMEOUT) -> list[str]:
    """SIGINT every node still running, SIGKILL any that has not exited `timeout` s later
    (saying which on stderr); returns the names of the killed ones."""
    for p in procs.values():
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    end = time.monotonic() + timeout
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
