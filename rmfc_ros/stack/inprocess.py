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
"""A flight's nodes in one process on one executor, lockstep or realtime, recorded (`rmfc run`)."""
from __future__ import annotations

import gc
import sys
import time
from pathlib import Path

import rclpy
from rclpy.parameter import Parameter

from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import EXTERNAL_WAIT
from rmfc_ros.ros import Terminated, default_environment
from rmfc_ros.ros.lifetime import (
    close_nodes,
    executor_kind,
    make_executor,
    no_collection_in_flight,
    signals_between_spins,
)
from rmfc_ros.ros.realtime import RealtimeScheduling
from rmfc_ros.stack.nodes import node_class
from rmfc_ros.stack.params import node_params, params_file_args


def run_stack(flight: Flight, bag: str | Path, wall_timeout: float = 600.0, start_timeout: float = 20.0,
              executor: str | None = None, params_files: tuple = ()) -> dict:
    """Fly `flight` through the ROS nodes on one executor (lifetime.make_executor),
    recording to `bag`. params_files: ROS params files every node reads (keyed /**),
    under the flight's own parameters. Returns the plant's timing and counters; `done`
    is False if the nodes never connected (start_timeout; EXTERNAL_WAIT s more for an
    external controller) or the run outlived wall_timeout -- never a hang."""
    default_environment()
    executor = executor_kind(executor)   # a bad choice fails before any node or bag exists
    if flight.external:                  # the plant waits for the user's node, and says why it ended
        start_timeout += EXTERNAL_WAIT
    file_args = params_file_args(params_files)
    # Ctrl-C and SIGTERM are taken between steps of the run (signals_between_spins), from rclpy's init to
    # the teardown: anywhere in it rclpy may be calling back into Python
    with signals_between_spins() as check_interrupt:
        ctx = rclpy.Context()
        rclpy.init(context=ctx, args=file_args)
        nodes, by_name, ex = [], {}, None
        try:
            # Created plant first, recorder last: DDS hands a message to its readers in the
            # order they were created, and the one executor runs their callbacks in that order,
            # so the plant takes cmd_wrench before the estimator and recorder do (measured in
            # 15 s realtime runs: odom->cmd_wrench latency p50 1.80 -> 1.66 ms, p99 2.42 -> 2.29 ms).
            for name, params in reversed(node_params(flight, bag)):
                by_name[name] = node_class(name)(context=ctx, parameter_overrides=[Parameter(k, value=v)
                                                                                   for k, v in params.items()])
                nodes.append(by_name[name])
                check_interrupt()
            plant, recorder = by_name["plant_node"], by_name["recorder_node"]   # lifetime.StackNode
            ex = make_executor(ctx, executor)
            for n in nodes:
                ex.add_node(n)
            t0 = time.monotonic()
            # one process: every node's thread at the flight's priority, for the flight alone
            with RealtimeScheduling(flight.realtime_priority) as scheduling:
                for note in scheduling.notes:
                    print(f"rmfc: {note}", file=sys.stderr)
                _spin(ex, plant, recorder, flight.mode, t0, wall_timeout, start_timeout, check_interrupt)
            wall = time.monotonic() - t0
            timing = plant.timing()
            result = {**timing, "done": plant.done and not plant.failed,
                      "failed": "plant_node" if plant.failed else None, "error": plant.failed, "wall_s": wall,
                      "rtf": plant.duration / wall, "step_wall_s": plant.stepping_time(),
                      "counts": dict(recorder.writer.counts), "recorder": recorder.summary()}
        finally:
            close_nodes(ex, nodes, ctx)
            gc.collect()         # the flight's cycles, once its nodes are destroyed (no_collection_in_flight)
        check_interrupt()        # a Ctrl-C during the teardown still ends the command as interrupted
        return result


def _spin(ex, plant, recorder, mode: str, t0: float, wall_timeout: float, start_timeout: float,
          check_interrupt) -> None:
    """Spin until the plant has ended and the recorder holds its last command (lockstep);
    check_interrupt() after each spin raises KeyboardInterrupt after a Ctrl-C (Terminated
    after SIGTERM): then the plant ends the run as interrupted, as a plant process does
    (run_node), and the recorder takes that last status before the signal goes on."""
    n_cmd = plant.n_steps + 1
    last_topic = recorder.get_namespace().rstrip("/") + "/ground_truth/cmd_wrench"
    with no_collection_in_flight():
        try:
            while time.monotonic() - t0 < wall_timeout:
                ex.spin_once(timeout_sec=0.1)
                check_interrupt()
                if not plant.started and time.monotonic() - t0 > start_timeout:
                    break
                if plant.done and (plant.failed or mode == "realtime" or recorder.write_error
                                   or recorder.count(last_topic) >= n_cmd):
                    break
        except KeyboardInterrupt as e:
            plant.interrupted("SIGTERM" if isinstance(e, Terminated) else "SIGINT")
            _drain(ex, 0.2)
            raise
        _drain(ex, 0.2, check_interrupt)


def _drain(ex, seconds: float, check_interrupt=lambda: None) -> None:
    """Let the recorder take what is still queued (the last status, ground_truth/disturbance of the end)."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)
        check_interrupt()
