"""All five nodes in one process on one executor, lockstep, recorded (rmfc run)."""
from __future__ import annotations

import time
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from rmfc_ros.controller_node import ControllerNode
from rmfc_ros.estimator_node import EstimatorNode
from rmfc_ros.node_common import default_environment
from rmfc_ros.recorder_node import RecorderNode
from rmfc_ros.trajectory_node import TrajectoryNode
from sim_node.plant_node import PlantNode


def _params(d: dict) -> list[Parameter]:
    return [Parameter(k, value=v) for k, v in d.items()]


def control_params(scenario: str, controller: str, options: dict | None = None,
                   gains_file: str = "") -> dict:
    p = {"controller": controller, "scenario": scenario, "gains_file": gains_file}
    p.update(options or {})
    return p


def run_stack(bag: str | Path, scenario: str = "basic", controller: str = "rmfc",
              options: dict | None = None, gains_file: str = "", duration: float = 40.0,
              noise_seed: int = -1, wall_timeout: float = 600.0, start_timeout: float = 20.0) -> dict:
    """Fly one lockstep run through the ROS nodes, recording to `bag`. Returns counters;
    `done` is False if the nodes never connected (start_timeout) or the run outlived
    wall_timeout -- never a hang."""
    default_environment()
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ctrl_p = control_params(scenario, controller, options, gains_file)
    sim = [Parameter("use_sim_time", value=True)]
    nodes = []
    try:
        plant = PlantNode(context=ctx, parameter_overrides=_params(
            {"scenario": scenario, "duration": duration, "noise_seed": noise_seed,
             # odom subscribers: recorder, controller and (but for BS) estimator
             "wait_for_subscribers": 2 if controller == "bs" else 3}))
        recorder = RecorderNode(context=ctx, parameter_overrides=_params({"bag": str(bag)}))
        nodes = [plant, recorder,
                 TrajectoryNode(context=ctx, parameter_overrides=sim),
                 ControllerNode(context=ctx, parameter_overrides=_params(ctrl_p) + sim)]
        if controller != "bs":
            nodes.append(EstimatorNode(context=ctx, parameter_overrides=_params(ctrl_p) + sim))
        ex = SingleThreadedExecutor(context=ctx)
        for n in nodes:
            ex.add_node(n)
        t0 = time.monotonic()
        n_cmd = plant.n_steps + 1
        cmd_topic = recorder.get_namespace().rstrip("/") + "/cmd_wrench"
        while time.monotonic() - t0 < wall_timeout:
            ex.spin_once(timeout_sec=0.1)
            if not plant.started and time.monotonic() - t0 > start_timeout:
                break
            if plant.done and recorder.count(cmd_topic) >= n_cmd:
                break
        # let the recorder take what is still queued (ground_truth/disturbance of the end)
        end = time.monotonic() + 0.2
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.02)
        wall = time.monotonic() - t0
        return {"done": plant.done, "steps": plant.sim.k, "deadline_misses": plant.deadline_misses,
                "wall_s": wall, "rtf": duration / wall, "counts": dict(recorder.writer.counts)}
    finally:
        for n in nodes:
            close = getattr(n, "close", None)
            if close:
                close()
            n.destroy_node()
        rclpy.shutdown(context=ctx)
