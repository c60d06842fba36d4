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
"""`rmfc table` through ROS against a real infrastructure failure: another plant on the
worker's domain (its /clock, its status) makes the table's plant refuse to fly (one plant,
one clock);
the flight is flown again once it is gone, counted as a retry, and scores as the same
flight headless. A flight the stack failed on every attempt is left out of its cell and
its pairs, never counted as diverged (rmfc_ros.experiments.stats)."""
import math
import threading

import pytest

from rmfc_ros.experiments.runs import fly_headless
from rmfc_ros.experiments.stats import summarize
from rmfc_ros.experiments.table_run import TableSpec, run_table


def row(controller, run, ise, diverged=False, infrastructure=None, retries=0):
    return {"controller": controller, "scenario": "basic", "run": run, "ise": ise, "isci": 1.0,
            "diverged": diverged, "infrastructure": infrastructure, "retries": retries, "seconds": 40.0}


def test_an_infrastructure_failure_is_left_out_of_its_cell_and_its_pairs():
    rows = [row("rmfc", k, 1.0 + k) for k in range(6)] + [row("bs", k, 2.0 + k) for k in range(5)]
    rows.append(row("bs", 5, math.nan, infrastructure="the recorder could not write: disk full", retries=2))
    bs = next(c for c in summarize(rows, ("controller", "scenario")) if c["controller"] == "bs")
    assert bs["flights"] == 5 and bs["diverged"] == 0 and bs["infrastructure_failures"] == 1
    assert bs["retries"] == 2 and bs["ise_median"] == 4.0
    assert bs["p_vs_rmfc"] is not None                       # paired on the 5 runs both flew


def test_the_table_flies_again_a_flight_the_stack_failed(tmp_path, domain, caplog):
    rclpy = pytest.importorskip("rclpy")
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.executors import SingleThreadedExecutor
    from rosgraph_msgs.msg import Clock

    from rmfc_ros.ros.lifetime import close_nodes
    from rmfc_ros.ros.qos import HEALTH_QOS
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=(domain + 1) % 101)   # the table's first worker's domain
    node = rclpy.create_node("other_plant", context=ctx)
    pub = node.create_publisher(Clock, "/clock", 10)
    # a plant whose flight started first: the table's plant refuses to start beside it, or
    # yields to it in flight if discovery was slower than its start (a busy machine)
    status = node.create_publisher(DiagnosticArray, "/diagnostics", HEALTH_QOS)
    status.publish(DiagnosticArray(status=[DiagnosticStatus(name="/other_plant", message="flying", values=[
        KeyValue(key="started_at", value="0.0")])]))
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    out = tmp_path / "table"
    gone = threading.Event()

    def other_stack():          # publishes /clock until the first attempt has failed
        while not gone.is_set():
            pub.publish(Clock())
            ex.spin_once(timeout_sec=0.05)
            if (out / "failed").exists() and any((out / "failed").iterdir()):
                close_nodes(ex, [node], ctx)
                gone.set()
    t = threading.Thread(target=other_stack, daemon=True)
    t.start()
    try:
        spec = TableSpec(scenarios=("basic",), controllers=("rmfc",), runs=1, profiles=("full",),
                         noise_levels=(), noise_runs=1, route="ros")
        res = run_table(spec, out, workers=1)
    finally:
        gone.set()
        t.join(timeout=10)
    # the other stack leaves once the first attempt has failed; a retry that starts before
    # its participant has left the plant's graph fails too (and is counted as such)
    failed = sorted(p.name for p in (out / "failed").iterdir())
    n = len(failed)
    assert 1 <= n <= 2 and failed[0].endswith(".attempt1"), failed
    assert res["meta"]["retries"] == n and res["meta"]["infrastructure_failures"] == 0, res["meta"]
    (cell,) = res["cells"]
    assert cell["flights"] == 1 and cell["diverged"] == 0 and cell["retries"] == n
    assert cell["ise_median"] == pytest.approx(fly_headless(spec.flights[0])["ise"], rel=1e-9)
    assert f"Infrastructure: {n} flights flown again" in (out / "table.md").read_text()
    # said in the table's own log (through the progress bars); the nodes' lines are in the worker's file
    assert f"flown again {n} times after an infrastructure failure" in caplog.text
    worker_log = (out / "logs" / "ros-worker-1.log").read_text()
    assert "infrastructure failure" in worker_log and "[plant_node]" in worker_log


def test_a_table_run_again_flies_the_flights_the_stack_failed_and_not_the_others(tmp_path):
    from rmfc_ros.experiments.table_run import Rows, plan
    spec = TableSpec(scenarios=("basic",), controllers=("rmfc", "bs"), runs=1, profiles=("full",),
                     noise_levels=(), noise_runs=1, route="ros")
    rows = Rows(tmp_path)
    ok, failed = spec.flights
    rows.add("ros", {**row("rmfc", 1, 0.001), "name": ok.name()})
    rows.add("ros", {**row("bs", 1, math.nan, infrastructure="the recorder could not write", retries=2),
                     "name": failed.name()})
    todo = plan(spec, Rows(tmp_path))          # read back from rows.jsonl, as a new run does
    assert [s.name() for s in todo["ros"]] == [failed.name()] and todo["headless"] == []
