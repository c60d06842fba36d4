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
"""A controller of the user's, outside the package (docs/controller-contract.md): the
example node flown through the documented switches (`rmfc run --external-controller`,
`ros2 launch ... controller:=external`), and `rmfc check` on it and on broken ones."""
import subprocess
import sys
import time
from pathlib import Path

import pytest
from processes import interrupt

from rmfc_ros.core.flight import Flight
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments.closed_loop import fly
from rmfc_ros.experiments.score import score_bag, score_line, score_vehicles

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "outside_node" / "pd_controller.py"
RMFC = [sys.executable, "-m", "rmfc_ros.cli"]


def start_example(log: Path, env=None):
    """The example node, its output in `log` (a pipe nobody reads until the end could fill
    and stall it)."""
    with open(log, "wb") as out:
        p = subprocess.Popen([sys.executable, str(EXAMPLE)], stdout=out, stderr=subprocess.STDOUT,
                             start_new_session=True, env=env)
    p.log = log
    return p


def ended(p, timeout=10.0) -> str:
    """The output of a node once it is gone (Ctrl-C to its group if still up)."""
    interrupt(p, timeout)
    return p.log.read_text(errors="replace")


def test_the_example_controller_flies_through_rmfc_run_external_controller_and_scores(tmp_path):
    bag = tmp_path / "ext"
    run = subprocess.Popen([*RMFC, "run", "--external-controller", "--scenario", "wind", "--duration", "12",
                            "--bag", str(bag)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    node = start_example(tmp_path / "node.log")   # after rmfc: the stack waits for it, not it for the stack
    try:
        out, err = run.communicate(timeout=240)
    finally:
        told = ended(node)
    assert run.returncode == 0, out + err + told
    assert "waiting up to 300 s for your controller" in err and "controller=external" in out
    s = score_bag(bag)
    assert s["complete"] and s["samples"] == 1201 and not s["lost"] and not s["rejected"]
    # it flew: the square's x leg (2 m from t = 5 s), tracked to within the tables' loss
    # rule, and no law of ours was in the stack (the bag's only commands are the node's)
    assert 1e-4 < s["ise"] < 0.05, s
    built_in = fly(Flight(scenario="wind", controller="bs", duration=12.0)).ise()
    assert s["ise"] > built_in       # a plain PD, against a tuned baseline


def test_an_external_controller_flies_only_through_ros_and_takes_no_gains():
    with pytest.raises(ConfigError, match="only through ROS"):
        fly(Flight(controller="external"))
    with pytest.raises(ConfigError, match="its own gains and options"):
        Flight(controller="external", gains_file="config/gains/paper/bs.yaml")
    p = subprocess.run([*RMFC, "run", "--external-controller", "--headless"], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 2 and p.stderr.strip().splitlines() == [
        "rmfc: error: --external-controller flies through ROS: not with --headless"]


def test_ros2_launch_controller_external_starts_all_but_the_controller(colcon_install, domain, tmp_path):
    _, env = colcon_install
    env = {**env, "ROS_DOMAIN_ID": str(domain)}
    bag = tmp_path / "launched"
    # the plant gives up after 90 s and says on what, well within this test's wait
    params = tmp_path / "plant.yaml"
    params.write_text("plant_node:\n  ros__parameters:\n    start_timeout: 90.0\n")
    launch = subprocess.Popen(["ros2", "launch", "rmfc_ros", "sim.launch.py", "controller:=external",
                               "duration:=5.0", "viz:=false", f"bag:={bag}", f"params_file:={params}"], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    node = start_example(tmp_path / "node.log", env=env)
    try:
        out, _ = launch.communicate(timeout=240)
    finally:
        told = ended(node)
    assert launch.returncode == 0, out[-3000:] + told[-2000:]
    assert "waiting up to 300 s for your controller" in out
    assert "controller_node" not in out and "estimator_node" not in out      # not started
    assert out.strip().splitlines()[-1] == score_line(score_vehicles(bag)[0])
    assert score_bag(bag)["complete"]


def test_the_plant_waits_for_the_recorder_to_match_an_outside_controller_that_reports_nothing():
    """The outside node publishes no status, so only the plant's graph shows its endpoints:
    a recorder that had not yet matched its cmd_wrench recorded none of a lockstep step's
    501 commands (fresh clone), while the plant, matched, flew them."""
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry

    from rmfc_ros.ros.health import topology_waiting
    from sim_node.start_gate import GraphNames, StartGate
    reports = {"/recorder": {"sub /cmd_wrench": (1, 0), "sub /odom": (1, 1)},
               "/plant_node": {"sub /cmd_wrench": (2, 1), "pub /odom": (1, 2)}}
    assert topology_waiting(reports) is None          # what it was told: nobody publishes
    outside = {"/my_controller": {"pub /cmd_wrench": 1, "sub /odom": 1}}
    assert topology_waiting(reports, outside) == "/recorder: sub /cmd_wrench matched with 0 of 1"
    reports["/recorder"]["sub /cmd_wrench"] = (1, 1)
    assert topology_waiting(reports, outside) is None
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        mine = rclpy.create_node("my_controller", context=ctx)
        mine.create_publisher(WrenchStamped, "cmd_wrench", 10)
        mine.create_subscription(Odometry, "odom", lambda m: None, 10)
        plant = rclpy.create_node("plant_node", context=ctx)
        plant.create_subscription(WrenchStamped, "cmd_wrench", lambda m: None, 10)
        gate = type("Gate", (), {"graph": GraphNames(plant)})()

        def settled(want):
            got, deadline = {}, time.monotonic() + 10.0
            while got != want and time.monotonic() < deadline:
                got = StartGate.silent_endpoints(gate, reports)
                time.sleep(0.05)
            return got
        assert settled(outside) == outside      # the plant's own endpoints are its report's, not counted twice
        # the names are read again when a topic's count changes: a node that joins is seen
        late = rclpy.create_node("late_listener", context=ctx)
        late.create_subscription(WrenchStamped, "cmd_wrench", lambda m: None, 10)
        both = {**outside, "/late_listener": {"sub /cmd_wrench": 1}}
        assert settled(both) == both
    finally:
        rclpy.shutdown(context=ctx)


def _broken(tmp_path, name: str, body: str) -> list[str]:
    """A controller that is the example with `command` changed (body: its new lines, c the
    example's command for odom o)."""
    path = tmp_path / f"{name}.py"
    path.write_text(
        "import math, runpy, rclpy\n"
        f"Base = runpy.run_path({str(EXAMPLE)!r})['PDController']\n"
        "class Broken(Base):\n"
        "    def command(self, o, r):\n"
        "        c = super().command(o, r)\n"
        "        k = (o.header.stamp.sec * 10**9 + o.header.stamp.nanosec) // 10**7\n"
        + "".join(f"        {line}\n" for line in body.splitlines()) +
        "        return c\n"
        "rclpy.init()\n"
        "try:\n"
        "    rclpy.spin(Broken())\n"
        "except BaseException:\n"
        "    pass\n")
    return [sys.executable, str(path)]


def check(tmp_path, name, command, *options):
    return subprocess.run([*RMFC, "check", "--out", str(tmp_path / name), *options, "--", *command],
                          capture_output=True, text=True, timeout=400)


@pytest.mark.wallclock
def test_rmfc_check_passes_the_example_in_both_time_modes(tmp_path):
    p = check(tmp_path, "good", [sys.executable, str(EXAMPLE)], "--flights", "hover", "step")
    assert p.returncode == 0, p.stdout + p.stderr
    lines = p.stdout.splitlines()
    flights = ["hover lockstep", "hover realtime", "step lockstep", "step realtime"]
    assert [line.split(":")[0] for line in lines[1:-1]] == flights
    assert all(line.endswith(": conforms") for line in lines[1:-1]), p.stdout
    # the built-in laws flew the same flights: their ISEs stand beside the node's
    assert "built-in ISE: rmfc " in lines[3] and ", bs " in lines[3]
    assert lines[-1].startswith("rmfc check: every flight conforms")


@pytest.mark.wallclock
def test_rmfc_check_names_a_command_stamped_one_period_late_and_a_nan_with_their_samples(tmp_path):
    late = _broken(tmp_path, "late", "ns = (k + 1) * 10**7\nc.header.stamp.sec, c.header.stamp.nanosec = "
                   "ns // 10**9, ns % 10**9")
    p = check(tmp_path, "late", late, "--flights", "hover", "--modes", "realtime")
    assert p.returncode == 1, p.stdout + p.stderr
    assert "hover realtime:" in p.stdout and "finding" in p.stdout
    assert ("a command stamped with no odom's stamp (+0.010 s from the odom before it; a command carries the "
            "stamp of the odom it answers)") in p.stdout
    assert "(first at sample 0, t=0.000 s)" in p.stdout and "stamp ahead of the clock" in p.stdout
    assert p.stdout.splitlines()[-1].startswith("rmfc check: 1 of 1 flights broke the contract")

    nan = _broken(tmp_path, "nan", "if k == 150:\n    c.wrench.force.z = math.nan")
    p = check(tmp_path, "nan", nan, "--flights", "hover", "--modes", "realtime")
    assert p.returncode == 1, p.stdout + p.stderr
    assert ("- a command with a NaN or infinite value (the plant refuses it) (first at sample 150, t=1.500 s)"
            in p.stdout), p.stdout
    assert "/plant_node refused commands" in p.stdout
    assert "no odom's stamp" not in p.stdout        # its stamps are right


def test_rmfc_check_names_a_controller_that_exits_before_the_flight(tmp_path):
    p = check(tmp_path, "gone", [sys.executable, "-c", "import sys; print('no node here'); sys.exit(3)"],
              "--flights", "hover", "--modes", "lockstep")
    assert p.returncode == 1
    assert "the flight did not finish: external_controller: no node here" in p.stdout, p.stdout
    p = check(tmp_path, "none", [])
    assert p.returncode == 2 and "no controller to check" in p.stderr
