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
"""Real-time scheduling (rmfc_ros.ros.realtime): SCHED_FIFO as ROS control stacks use it,
nodes that block instead of spin at that priority, a refusal that is one line, and a
realtime flight that holds its rate beside CPU burners. Every process a test starts is
ended by its PID, whatever happens: a FIFO thread that spins owns its core."""
import os
import subprocess
import sys
import threading
import time
from contextlib import contextmanager

import numpy as np
import psutil
import pytest

from rmfc_ros.core.flight import Flight
from rmfc_ros.experiments.score import score_bag
from rmfc_ros.ros.realtime import RealtimeScheduling, policy
from rmfc_ros.stack.params import node_params, ros_args
from rmfc_ros.stack.processes import node_executable, run_processes, stop_processes

PRIORITY = 20


@contextmanager
def burners(n: int):
    """n processes that burn a CPU each at normal priority, killed by PID at the end."""
    procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    try:
        yield procs
    finally:
        for p in procs:
            p.kill()
            p.wait()


# what an unprivileged user has: RLIMIT_RTPRIO 0 and no CAP_SYS_NICE, for the command and
# every process it starts (util-linux's prlimit and setpriv: no preexec_fn in a threaded runner)
WITHOUT_SYS_NICE = ["prlimit", "--rtprio=0:0", "setpriv", "--bounding-set", "-sys_nice", "--"]


def test_every_thread_goes_to_fifo_and_back():
    seen = {}

    def worker(ready, done):
        ready.set()
        done.wait()
        seen["worker"] = policy()
    ready, done = threading.Event(), threading.Event()
    t = threading.Thread(target=worker, args=(ready, done))
    t.start()
    ready.wait()
    with RealtimeScheduling(PRIORITY, lock_memory=True) as rt:
        assert rt.notes == []
        assert policy() == (os.SCHED_FIFO, PRIORITY)
        done.set()
        t.join()
        assert seen["worker"] == (os.SCHED_FIFO, PRIORITY)     # a thread made before apply() too
    assert policy() == (os.SCHED_OTHER, 0)


@pytest.mark.parametrize("cpus, why", [("a,b", "must be comma-separated CPU numbers"),
                                       ("999", "this machine has CPUs")])
def test_a_bad_cpu_list_is_one_line(cpus, why):
    with pytest.raises(ValueError, match=why):
        RealtimeScheduling(PRIORITY, cpus=cpus)


def test_without_permission_the_refusal_is_one_line_and_the_flight_flies(tmp_path):
    """A user without CAP_SYS_NICE and RLIMIT_RTPRIO 0: every node says once that the OS
    refused, and the flight flies at normal priority (exit 0, a complete bag). Lockstep, so
    that what it shows does not hang on the machine's load: at normal priority a realtime
    flight beside the rest of the suite may not hold its rate, and says so."""
    bag = tmp_path / "bag"
    p = subprocess.run([*WITHOUT_SYS_NICE, sys.executable, "-m", "rmfc_ros.cli", "run", "--processes",
                        "--realtime-priority", str(PRIORITY), "--duration", "2", "--no-viz", "--bag", str(bag)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "lockstep, processes" in p.stdout and score_bag(bag)["complete"]
    logs = {f.stem: f.read_text() for f in (tmp_path / "bag.logs").glob("*.log")}
    for name in ("plant_node", "controller_node", "estimator_node", "trajectory_node", "recorder_node"):
        refused = [line for line in logs[name].splitlines() if "refused by the OS" in line]
        assert len(refused) == 1, (name, logs[name])
        assert "needs CAP_SYS_NICE or RLIMIT_RTPRIO" in refused[0] and "running at normal priority" in refused[0]
    assert "Traceback" not in p.stderr + "".join(logs.values())


def _cpu(procs: dict) -> dict:
    out = {}
    for name, p in procs.items():
        try:
            t = psutil.Process(p.pid).cpu_times()
            out[name] = t.user + t.system
        except psutil.NoSuchProcess:
            pass
    return out


@pytest.mark.wallclock     # two FIFO stacks at once on two cores (the burners' test beside it) share them
def test_the_whole_stack_at_fifo_priority_blocks_while_it_waits_for_its_start_and_after_its_end(tmp_path):
    """Every node at SCHED_FIFO (the plant 20, the others below it), realtime: while they
    wait for the start (the plant's 3 s start_settle, every link matched) and after the end
    (the plant gone, the others still up), each takes under 5 % of a core. A node that
    spun at FIFO starved the machine: the law nodes once sat in OpenBLAS's busy wait."""
    flight = Flight(duration=2.0, mode="realtime", viz=False, realtime_priority=PRIORITY)
    specs = node_params(flight, tmp_path / "bag")
    specs[-1][1]["start_settle"] = 3.0
    specs[-1][1]["timing_file"] = str(tmp_path / "timing.json")
    procs, samples = {}, []
    try:
        for name, params in specs:
            procs[name] = subprocess.Popen([node_executable(name), *ros_args(params)], stdout=subprocess.DEVNULL,
                                           stderr=subprocess.DEVNULL)
        plant = procs["plant_node"]
        end = time.monotonic() + 90
        policies = {}
        while plant.poll() is None and time.monotonic() < end:
            samples.append((time.monotonic(), _cpu(procs)))
            policies.update(_policies(procs))
            time.sleep(0.1)
        assert plant.returncode == 0
        for _ in range(30):               # 3 s after the end: the other nodes wait for SIGINT
            samples.append((time.monotonic(), _cpu(procs)))
            time.sleep(0.1)
        # the plant highest, the laws below it, then the trajectory, then the recorder
        assert policies == {"recorder_node": (os.SCHED_FIFO, 17), "trajectory_node": (os.SCHED_FIFO, 18),
                            "controller_node": (os.SCHED_FIFO, 19), "estimator_node": (os.SCHED_FIFO, 19),
                            "plant_node": (os.SCHED_FIFO, 20)}
    finally:
        stop_processes(procs)
    import json
    times = json.loads((tmp_path / "timing.json").read_text())["publish_times"]
    first, last = times[0], times[-1]

    def share(name, a, b):
        inside = [(t, c[name]) for t, c in samples if a <= t <= b and name in c]
        (t0, c0), (t1, c1) = inside[0], inside[-1]
        assert t1 - t0 > 1.0, (name, a, b)
        return (c1 - c0) / (t1 - t0)
    for name in procs:
        waiting = share(name, first - 2.6, first - 0.2)
        assert waiting < 0.05, f"{name} took {waiting:.0%} of a core while it waited for the start"
        if name != "plant_node":
            after = share(name, last + 0.5, samples[-1][0])
            assert after < 0.05, f"{name} took {after:.0%} of a core after the end"


def _policies(procs: dict) -> dict:
    """{node: (policy, priority)} of the nodes still running, once each has its own set
    (run_node applies it once the node exists)."""
    out = {}
    for name, p in procs.items():
        try:
            got = os.sched_getscheduler(p.pid), os.sched_getparam(p.pid).sched_priority
        except ProcessLookupError:
            continue
        if got[0] == os.SCHED_FIFO:
            out[name] = got
    return out


@pytest.mark.wallclock     # its burners and its FIFO stack would slow whatever ran beside it
def test_realtime_across_processes_at_priority_beside_four_burners_holds_every_period(tmp_path):
    """Four processes burning a CPU each on this 2-core machine, a realtime flight across
    processes at priority: no failsafe, the periods late a small fraction of the 5 %
    budget (measured: 1-4 of 1,001 alone, 13 beside the rest of the suite), the bag
    complete. Without priority a 20 s flight beside two burners had 1,817 of 2,001
    commands late (bench/stack.py --load)."""
    with burners(4):
        info = run_processes(Flight(scenario="wind", duration=10.0, mode="realtime", viz=False,
                                    realtime_priority=PRIORITY), tmp_path / "bag", wall_timeout=120)
    assert info["done"], info
    assert info["late_periods"] <= 25 and info["late_commands"] <= 25, info      # half the budget
    lat = np.array(info["latencies"])
    assert len(lat) == 1001
    assert score_bag(tmp_path / "bag")["complete"]
