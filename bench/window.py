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
"""Where the realtime odom -> cmd_wrench latency goes: every subscription callback of a
one-process realtime run, timed in place and charged to the window of the sample it ran
in (from the plant's odom publish to its taking the matching cmd_wrench).

    .venv/bin/python bench/window.py [--duration 15] [--executor events]

Prints, per callback (node:topic:function), its mean and p99 time inside the window, and
for the slowest 2 % of windows against the median ones, so a tail can be traced to the
callback that makes it. The rest of the latency is rclpy's: taking, deserializing and
dispatching each message.
"""
from __future__ import annotations

import argparse
import collections
import tempfile
import time

import numpy as np
from rclpy.node import Node

from rmfc_ros.core.flight import Flight
from rmfc_ros.ros import default_environment
from rmfc_ros.stack.inprocess import run_stack


def timed_run(duration: float, executor: str):
    """(run_stack's info, [(callback name, start, end)] wall seconds, monotonic)."""
    log = []
    create = Node.create_subscription

    def create_timed(self, msg_type, topic, callback, *args, **kw):
        name = f"{self.get_name()}:{topic}:{getattr(callback, '__name__', '?')}"

        def timed(msg):
            t0 = time.monotonic()
            callback(msg)
            log.append((name, t0, time.monotonic()))
        return create(self, msg_type, topic, timed, *args, **kw)

    Node.create_subscription = create_timed
    try:
        with tempfile.TemporaryDirectory() as d:
            info = run_stack(Flight(duration=duration, mode="realtime"), f"{d}/bag", executor=executor)
    finally:
        Node.create_subscription = create
    return info, log


def windows(info, log):
    """{callback name: (K,) seconds inside each sample's window}, latencies (K,) [s].

    The plant lists latencies in the order the commands came, so they line up with the
    samples only when every sample was answered within its period; otherwise ValueError."""
    sent = np.array(info["publish_times"])
    lat = np.array(info["latencies"])
    if len(lat) != len(sent) or info["late_commands"]:
        raise ValueError(f"{len(lat)} of {len(sent)} samples answered, {info['late_commands']} late: "
                         "the windows cannot be told apart")
    K = len(lat)
    per = collections.defaultdict(lambda: np.zeros(K))
    for name, a, b in log:
        k = int(np.searchsorted(sent, a)) - 1
        if 0 <= k < K and a < sent[k] + lat[k]:
            per[name][k] += min(b, sent[k] + lat[k]) - a   # the part inside the window
    return dict(per), lat


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=15.0)
    ap.add_argument("--executor", default="events", choices=("events", "single"))
    a = ap.parse_args()
    default_environment()
    info, log = timed_run(a.duration, a.executor)
    try:
        per, lat = windows(info, log)
    except ValueError as e:
        raise SystemExit(f"bench/window.py: {e}; run it on a calmer machine or a shorter flight") from None
    if not len(lat):
        raise SystemExit("no command was answered: nothing to attribute")
    ms = 1e3
    order = np.argsort(lat)
    top = order[-max(1, len(order) // 50):]
    mid = order[len(order) // 2 - len(order) // 50: len(order) // 2 + len(order) // 50 + 1]
    print(f"# {a.executor}, {a.duration:g} s realtime, one process: latency p50 "
          f"{np.median(lat) * ms:.2f} ms  p99 {np.percentile(lat, 99) * ms:.2f} ms")
    print(f"{'callback':48s} {'mean':>7s} {'p99':>7s} {'slowest 2%':>11s} {'median':>7s}  [ms]")
    for name in sorted(per):
        v = per[name] * ms
        print(f"{name:48s} {v.mean():7.3f} {np.percentile(v, 99):7.3f} {v[top].mean():11.3f} {v[mid].mean():7.3f}")
    tot = sum(per.values()) * ms
    print(f"{'all callbacks':48s} {tot.mean():7.3f} {np.percentile(tot, 99):7.3f} "
          f"{tot[top].mean():11.3f} {tot[mid].mean():7.3f}")
    print(f"{'latency':48s} {lat.mean() * ms:7.3f} {np.percentile(lat, 99) * ms:7.3f} "
          f"{lat[top].mean() * ms:11.3f} {lat[mid].mean() * ms:7.3f}")


if __name__ == "__main__":
    main()
