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
"""The ROS 2 user's route through the real tools, on a colcon build of the package:
`ros2 launch`, `ros2 run`, `ros2 topic`, `ros2 param`, `ros2 lifecycle`, Ctrl-C."""
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from processes import interrupt

from rmfc_ros.core.flight import Flight
from rmfc_ros.experiments.score import bag_series, score_bag, score_line, score_vehicles
from rmfc_ros.stack.inprocess import run_stack
from rmfc_ros.stack.params import node_params, ros_args


def ros2(env, *args, timeout=60, check=True):
    p = subprocess.run(["ros2", *args], env={**env, "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]},
                       capture_output=True, text=True, timeout=timeout)
    if check:
        assert p.returncode == 0, f"ros2 {' '.join(args)}: {p.stdout}{p.stderr}"
    return p


def start(env, *cmd, log):
    """A process in its own group, as a shell starts it (Ctrl-C reaches the group)."""
    return subprocess.Popen(list(cmd), env={**env, "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]},
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def run_for(env, seconds: float, *cmd) -> str:
    """The output of a command that runs until Ctrl-C (ros2 topic hz), after `seconds`."""
    p = subprocess.Popen(list(cmd), env={**env, "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]},
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    time.sleep(seconds)
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=10)
    return out


def test_ros2_launch_flies_a_lockstep_flight_that_scores_as_rmfc_run(colcon_install, domain, tmp_path):
    _, env = colcon_install
    bag = tmp_path / "launched"
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "sim.launch.py", "scenario:=payload", "controller:=rmfc",
                        "duration:=5.0", f"bag:={bag}"], env={**env, "ROS_DOMAIN_ID": str(domain)},
                       capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "flight complete" in p.stdout + p.stderr
    alone = run_stack(Flight(scenario="payload", duration=5.0), tmp_path / "alone")
    assert alone["done"]
    launched, solo = score_bag(bag), score_bag(tmp_path / "alone")
    assert launched["complete"] and launched["samples"] == 501
    assert launched["ise"] == solo["ise"] and launched["isci"] == solo["isci"]
    # the launch's last line is the bag's score, as `rmfc score` prints it, and every node
    # ends by itself with the plant: none is signalled
    out = p.stdout + p.stderr
    assert p.stdout.strip().splitlines()[-1] == score_line(score_vehicles(bag)[0])
    assert "sending signal" not in out and out.count("process has finished cleanly") == 6, out[-3000:]


def test_ros2_launch_flies_the_rotorpy_plant_as_headless(colcon_install, domain, tmp_path):
    """plant:=rotorpy with no vehicle: RotorPy's Crazyflie, its nominal model for the law."""
    pytest.importorskip("rotorpy")
    from rmfc_ros.experiments.closed_loop import fly
    _, env = colcon_install
    bag = tmp_path / "launched"
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "sim.launch.py", "plant:=rotorpy", "scenario:=wind",
                        "controller:=se3", "duration:=3.0", "viz:=false", f"bag:={bag}"],
                       env={**env, "ROS_DOMAIN_ID": str(domain)}, capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stdout + p.stderr
    launched = score_bag(bag)
    log = fly(Flight(plant="rotorpy", scenario="wind", controller="se3", duration=3.0))
    assert launched["complete"] and launched["samples"] == 301
    assert launched["ise"] == pytest.approx(log.ise(), rel=1e-9, abs=1e-15)


def test_ros2_launch_refuses_bad_arguments_in_one_line_before_any_node_starts(colcon_install, domain, tmp_path):
    _, env = colcon_install
    env = {**env, "ROS_DOMAIN_ID": str(domain)}
    used = tmp_path / "used"
    used.mkdir()
    (used / "x").write_text("")
    cases = {("sim.launch.py", "controller:=foo"): "unknown controller 'foo'",
             ("sim.launch.py", "duration:=ten"): "duration:=ten is not a number",
             ("sim.launch.py", "record:=maybe"): "record:=maybe must be true or false",
             ("sim.launch.py", f"bag:={used}"): f"bag directory {used} exists and is not empty",
             ("fleet.launch.py", "n:=0"): "n:=0: a fleet has 1 to 50 vehicles",
             ("fleet.launch.py", "n:=two"): "n:=two is not an integer"}
    for (launch, arg), why in cases.items():
        p = subprocess.run(["ros2", "launch", "rmfc_ros", launch, arg], env=env, capture_output=True, text=True,
                           timeout=60, cwd=tmp_path)
        assert p.returncode == 2 and p.stderr.startswith(f"ros2 launch rmfc_ros: error: {why}"), (arg, p.stderr)
        assert p.stderr.count("\n") == 1, p.stderr
        assert "process started" not in p.stdout and "Traceback" not in p.stdout + p.stderr
    assert sorted(f.name for f in tmp_path.iterdir()) == ["used"]      # no bag directory left behind


def test_ros2_launch_with_record_false_flies_without_a_bag(colcon_install, domain, tmp_path):
    _, env = colcon_install
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "sim.launch.py", "duration:=2.0", "record:=false"],
                       env={**env, "ROS_DOMAIN_ID": str(domain)}, capture_output=True, text=True, timeout=120,
                       cwd=tmp_path)
    out = p.stdout + p.stderr
    assert p.returncode == 0 and "flight complete (not recorded)" in out, out[-3000:]
    assert "recorder_node" not in out and list(tmp_path.iterdir()) == []


def _wait_for_sim_time(t: float, timeout: float = 90.0) -> None:
    """Until /clock on this test's domain passes t [s] (the flight flies)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from rmfc_ros.ros.lifetime import close_nodes
    from rmfc_ros.ros.qos import clock_subscription
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("waiter", context=ctx)
    now = [0.0]
    clock_subscription(node, lambda m: now.__setitem__(0, m.clock.sec + m.clock.nanosec * 1e-9))
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    try:
        end = time.monotonic() + timeout
        while now[0] < t:
            assert time.monotonic() < end, f"the flight never reached t = {t} s"
            ex.spin_once(timeout_sec=0.05)
    finally:
        close_nodes(ex, [node], ctx)


def test_ctrl_c_of_a_launch_mid_flight_records_the_interruption_and_ends_on_the_score(
        colcon_install, domain, tmp_path):
    """Ctrl-C in the terminal of a launch mid-flight: every node gets SIGINT at once. The
    recorder used to close first, and `rmfc score` said "no plant status in the bag: the
    outcome of the run is unknown"; now it takes the plant's last status, which says
    interrupted, and the launch ends on that score line, exit 1."""
    _, env = colcon_install
    bag = tmp_path / "b"
    p = subprocess.Popen(["ros2", "launch", "rmfc_ros", "sim.launch.py", "duration:=40.0", "viz:=false",
                          f"bag:={bag}"], env={**env, "ROS_DOMAIN_ID": str(domain)}, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        _wait_for_sim_time(1.0)
        assert interrupt(p, timeout=20.0) < 20.0
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    out = p.stdout.read()
    assert p.returncode == 1, out[-3000:]
    s = score_bag(bag)
    assert not s["complete"] and "interrupted by SIGINT at t=" in (s["reason"] or ""), \
        (s["outcome"], s["reason"], s["problems"], out[-3000:])
    assert out.strip().splitlines()[-2] == score_line(score_vehicles(bag)[0]), out[-3000:]
    assert "Caught exception in launch" not in out and "Traceback" not in out, out[-3000:]


def test_ros2_launch_exits_1_when_the_flight_fails(colcon_install, domain, tmp_path):
    """A flight that fails (eq. 8's literal estimator with kappa = 0 diverges: the gates
    refuse what it makes, the failsafe ends the run) makes the launch exit 1 saying so; a
    gains file that does not exist is refused before any node starts."""
    import yaml
    _, env = colcon_install
    env = {**env, "ROS_DOMAIN_ID": str(domain)}
    gains, params = tmp_path / "g.yaml", tmp_path / "p.yaml"
    gains.write_text(yaml.safe_dump({"rmfc": {"kappa": [0.0] * 6}}))
    params.write_text(yaml.safe_dump({n: {"ros__parameters": {"estimator_mode": "literal"}}
                                      for n in ("controller_node", "estimator_node")}))
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "sim.launch.py", "scenario:=payload", "controller:=rmfc",
                        "duration:=20.0", f"bag:={tmp_path / 'b'}", f"gains_file:={gains}", f"params_file:={params}"],
                       env=env, capture_output=True, text=True, timeout=180)
    # the score line and why, last, and the score's exit code; no exception in launch (a
    # failed flight ended with "Caught exception in launch", then "Cannot shutdown a ROS
    # adapter that is not running")
    last = p.stdout.strip().splitlines()[-2:]
    assert p.returncode == 1, p.stdout[-3000:]
    assert "-- INCOMPLETE: the run failed: failsafe at t = " in last[0], last
    assert last[1] == "the run failed: plant_node exited 1", last
    assert "Caught exception in launch" not in p.stdout + p.stderr, p.stdout[-3000:]
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "sim.launch.py", f"bag:={tmp_path / 'c'}",
                        "gains_file:=/no/such/gains.yaml"], env=env, capture_output=True, text=True, timeout=180)
    assert p.returncode == 2 and "gains file /no/such/gains.yaml does not exist" in p.stdout + p.stderr
    assert "process started" not in p.stdout + p.stderr and not (tmp_path / "c").exists()


@pytest.mark.wallclock
def test_ros2_run_of_every_node_flies_and_ctrl_c_ends_them_within_5_s(colcon_install, domain, tmp_path):
    _, env = colcon_install
    bag = tmp_path / "run"
    procs = {}
    with open(tmp_path / "nodes.log", "w") as log:
        try:
            for name, params in node_params(Flight(scenario="wind", duration=2.0), bag):
                procs[name] = start(env, "ros2", "run", "rmfc_ros", name, *ros_args(params), log=log)
            assert procs["plant_node"].wait(timeout=120) == 0, (tmp_path / "nodes.log").read_text()
            ended = {name: interrupt(p) for name, p in procs.items() if name != "plant_node"}
        finally:
            for p in procs.values():
                if p.poll() is None:
                    os.killpg(p.pid, signal.SIGKILL)
    assert set(ended) == {"recorder_node", "viz_node", "trajectory_node", "controller_node", "estimator_node"}
    assert max(ended.values()) <= 5.0, ended
    s = score_bag(bag)
    assert s["complete"] and s["samples"] == 201
    assert s["ise"] == score_bag(_solo(tmp_path, "wind", 2.0))["ise"]


def _solo(tmp_path, scenario, duration):
    bag = tmp_path / f"solo-{scenario}"
    assert run_stack(Flight(scenario=scenario, duration=duration), bag)["done"]
    return bag


@pytest.mark.wallclock
def test_a_realtime_flight_through_the_cli_tools(colcon_install, domain, tmp_path):
    """ros2 topic hz near 100 Hz, /tf in a second process, a parameter that acts
    (max_tilt bounds the tilt from then on) and one that is refused, and a deactivated
    controller handing the vehicle to the plant's failsafe: the launch then fails."""
    _, env = colcon_install
    bag = tmp_path / "rt"
    # at priority the ros2 CLI start-ups beside the flight (most of a core for a second each)
    # cannot starve it; the params file's command timeout is the one the failsafe names
    params = tmp_path / "plant.yaml"
    params.write_text("plant_node:\n  ros__parameters:\n    command_timeout: 0.5\n")
    # the /tf listener is up before the flight is: its first transform is sample 0's
    echo = subprocess.Popen(["ros2", "topic", "echo", "--once", "--timeout", "90", "/tf", "tf2_msgs/msg/TFMessage"],
                            env={**env, "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]}, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    time.sleep(3.0)
    with open(tmp_path / "launch.log", "w") as log:
        launch = start(env, "ros2", "launch", "rmfc_ros", "sim.launch.py", "scenario:=basic", "mode:=realtime",
                       "duration:=30.0", "realtime_priority:=20", f"bag:={bag}", f"params_file:={params}", log=log)
        try:
            tf, _ = echo.communicate(timeout=100)   # the flight is on
            on = time.monotonic()
            assert "child_frame_id: base_link" in tf and "frame_id: odom" in tf, tf
            ok = ros2(env, "param", "set", "--timeout", "10", "/controller_node", "max_tilt", "0.1")
            assert "Set parameter successful" in ok.stdout
            # realtime: sim time runs at most as fast as wall time and the first transform
            # was sample 0's, so this bounds the sim time the bound applied from
            t_set = time.monotonic() - on + 1.0
            no = ros2(env, "param", "set", "--timeout", "10", "/controller_node", "controller", "bs", check=False)
            assert "Setting parameter failed" in no.stdout + no.stderr and "fixed for the run" in no.stdout + no.stderr
            got = ros2(env, "param", "get", "--timeout", "10", "/controller_node", "controller")
            assert got.stdout.split()[-1] == "rmfc"
            hz = run_for(env, 7.0, "ros2", "topic", "hz", "/odom", "--window", "100")
            rates = [float(r) for r in re.findall(r"average rate: ([0-9.]+)", hz)]
            assert rates and 90.0 <= rates[-1] <= 110.0, hz
            assert t_set < 9.0, f"the parameter came too late to test it (t = {t_set:.1f} s)"
            # deactivated in the square's calm leg (about 14-26 s: no corner), since the plant
            # then holds the last command for command_timeout: held through a corner's torques
            # it tilts the vehicle past any bound (sim time <= wall time since the first /tf)
            time.sleep(max(0.0, 17.0 - (time.monotonic() - on)))
            out = ros2(env, "lifecycle", "set", "/controller_node", "deactivate")
            assert "Transitioning successful" in out.stdout
            rc = launch.wait(timeout=60)
        finally:
            if launch.poll() is None:
                interrupt(launch)
    assert rc != 0, (tmp_path / "launch.log").read_text()
    s = score_bag(bag)
    assert s["outcome"] == "failed" and "failsafe" in s["reason"] and "for 0.5 s" in s["reason"]   # the params file
    series = bag_series(bag)
    t, q, cmd = series["t"], series["q_true"], series["cmd"]
    tilt = np.hypot(q[:, 3], q[:, 4])
    # to the last command the controller sent: the failsafe comes command_timeout (0.5 s) later
    after = (t > t_set + 0.5) & (t < float(s["failsafe_t"]) - 0.5)
    # where the controller kept up: the plant holds the last command while none newer has
    # come (up to command_timeout), and a command held through a stall of the controller
    # (a CLI start-up taking the cores) tilts the vehicle as no bound can; those stretches
    # (3 samples or more of the same applied command) and 1 s after each are left out
    held = np.r_[False, np.all(cmd[1:] == cmd[:-1], axis=1)]
    runs = np.convolve(held, np.ones(3), "same") >= 3
    upset = np.zeros_like(held)
    for k in np.flatnonzero(runs):
        upset[k:k + 100] = True
    # the commanded tilt is bounded at 0.1 rad; the attitude loop overshoots it a little
    # (0.14-0.16 rad seen), against 0.34 rad without the bound
    kept = after & (t > 5.0) & ~upset
    assert kept.sum() > 500 and tilt[kept].max() < 0.2, (kept.sum(), upset[after].sum())


@pytest.mark.wallclock
def test_ros2_lifecycle_drives_the_controller(colcon_install, domain, tmp_path):
    _, env = colcon_install
    with open(tmp_path / "ctrl.log", "w") as log:
        node = start(env, "ros2", "run", "rmfc_ros", "controller_node", "--ros-args", "-p", "autostart:=false",
                     log=log)
        try:
            deadline = time.monotonic() + 30
            while "/controller_node" not in ros2(env, "lifecycle", "nodes").stdout:
                assert time.monotonic() < deadline, "the managed node never appeared"
                time.sleep(0.5)
            assert ros2(env, "lifecycle", "get", "/controller_node").stdout.startswith("unconfigured")
            # configure loads and validates the gains: a missing file fails the transition
            ros2(env, "param", "set", "/controller_node", "gains_file", "/no/such/gains.yaml")
            bad = ros2(env, "lifecycle", "set", "/controller_node", "configure", check=False)
            assert "Transitioning failed" in bad.stdout + bad.stderr
            assert ros2(env, "lifecycle", "get", "/controller_node").stdout.startswith("unconfigured")
            ros2(env, "param", "set", "/controller_node", "gains_file", "''")
            ros2(env, "param", "set", "/controller_node", "controller", "indi")   # unconfigured: allowed
            assert "successful" in ros2(env, "lifecycle", "set", "/controller_node", "configure").stdout
            assert ros2(env, "lifecycle", "get", "/controller_node").stdout.startswith("inactive")
            refused = ros2(env, "param", "set", "--timeout", "10", "/controller_node", "controller", "bs", check=False)
            assert "fixed for the run" in refused.stdout + refused.stderr       # configured: refused
            for transition, state in (("activate", "active"), ("deactivate", "inactive"), ("cleanup", "unconfigured")):
                assert "successful" in ros2(env, "lifecycle", "set", "/controller_node", transition).stdout
                assert ros2(env, "lifecycle", "get", "/controller_node").stdout.startswith(state)
            assert interrupt(node) <= 5.0
        finally:
            if node.poll() is None:
                os.killpg(node.pid, signal.SIGKILL)
    assert "configure failed: gains file /no/such/gains.yaml does not exist" in (tmp_path / "ctrl.log").read_text()


@pytest.mark.wallclock
def test_a_best_effort_clock_drives_the_reference(colcon_install, domain, tmp_path):
    """What `ros2 bag play --clock` publishes (best effort, rclcpp's ClockQoS) runs the
    trajectory node started with the QoS override for it; its reliable default does not
    match such a publisher (as an rclcpp subscriber would not)."""
    import rclpy
    from rosgraph_msgs.msg import Clock
    from trajectory_msgs.msg import MultiDOFJointTrajectory

    from rmfc_ros.ros import messages as M
    from rmfc_ros.ros.qos import CLOCK_QOS, LOOP_QOS
    _, env = colcon_install
    got = {}
    for reliability in ("best_effort", "reliable"):
        with open(tmp_path / f"{reliability}.log", "w") as log:
            traj = start(env, "ros2", "run", "rmfc_ros", "trajectory_node", "--ros-args", "-p", "use_sim_time:=true",
                         "-p", f"qos_overrides./clock.subscription.reliability:={reliability}", log=log)
            ctx = rclpy.Context()
            rclpy.init(context=ctx)
            try:
                node = rclpy.create_node("bag_player", context=ctx)
                pub = node.create_publisher(Clock, "/clock", CLOCK_QOS)
                refs = []
                node.create_subscription(MultiDOFJointTrajectory, "/reference", refs.append, LOOP_QOS)
                ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
                ex.add_node(node)
                k, end = 0, time.monotonic() + 8.0
                while time.monotonic() < end and len(refs) < 20:
                    k += 1
                    pub.publish(M.clock_msg(M.step_ns(k, 0.01)))
                    ex.spin_once(timeout_sec=0.01)
                got[reliability] = len(refs)
            finally:
                rclpy.shutdown(context=ctx)
                interrupt(traj)
    assert got["best_effort"] >= 20 and got["reliable"] == 0, got


@pytest.mark.wallclock
@pytest.mark.parametrize("mode", ["realtime", "lockstep"])
def test_nodes_started_by_hand_with_their_defaults_fly_in_both_time_modes(colcon_install, domain, tmp_path, mode):
    """`ros2 run` of each node with no QoS override: the plant's /clock reaches the
    trajectory node's default subscription in realtime as in lockstep, and the flight
    completes."""
    _, env = colcon_install
    others = ["trajectory_node", "estimator_node", "controller_node"]
    with open(tmp_path / "nodes.log", "w") as log:
        procs = [start(env, "ros2", "run", "rmfc_ros", n, "--ros-args", "-p", "use_sim_time:=true", log=log)
                 for n in others]
        try:
            plant = subprocess.run(["ros2", "run", "rmfc_ros", "plant_node", "--ros-args", "-p", f"mode:={mode}",
                                    "-p", "duration:=2.0", "-p", f"wait_for_nodes:={','.join(others)}"],
                                   env={**env, "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]}, capture_output=True,
                                   text=True, timeout=120)
        finally:
            for p in procs:
                interrupt(p)
    assert plant.returncode == 0, plant.stdout[-2000:] + plant.stderr[-2000:] + (tmp_path / "nodes.log").read_text()
    assert "200 steps in" in plant.stdout + plant.stderr and "FAILSAFE" not in plant.stdout + plant.stderr


def test_a_fleet_of_three_has_one_clock_and_each_bag_scores_as_its_flight_alone(colcon_install, domain, tmp_path):
    from rmfc_ros.bag.mcap_io import read_bag
    _, env = colcon_install
    root = tmp_path / "fleet"
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "fleet.launch.py", "n:=3", "scenario:=payload",
                        "controller:=rmfc", "duration:=3.0", f"bag:={root}"],
                       env={**env, "ROS_DOMAIN_ID": str(domain)}, capture_output=True, text=True, timeout=300)
    errors = [line for line in (p.stdout + p.stderr).splitlines() if "ERROR" in line]
    assert p.returncode == 0, "\n".join(errors[:20]) + "\n...\n" + p.stdout[-2000:] + p.stderr[-2000:]
    # at the end every node exits by itself with its plant: none is signalled, none died
    out = p.stdout + p.stderr
    assert "sending signal" not in out and out.count("process has finished cleanly") == 18, out[-3000:]
    assert "process has died" not in out, out[-3000:]
    solo = score_bag(_solo(tmp_path, "payload", 3.0))
    for k in (1, 2, 3):
        bag = root / f"uav{k}"
        s = score_bag(bag, namespace=f"/uav{k}")
        assert s["complete"] and s["samples"] == 301, s
        assert s["ise"] == solo["ise"] and s["isci"] == solo["isci"]
        msgs = read_bag(bag, topics=["/clock", f"/uav{k}/reference", f"/uav{k}/odom"])
        assert [len(msgs[t]) for t in msgs] == [301, 301, 301]     # one clock, one reference each
        odom = msgs[f"/uav{k}/odom"][0][1]
        assert (odom.header.frame_id, odom.child_frame_id) == (f"uav{k}/odom", f"uav{k}/base_link")
        assert score_line(score_vehicles(bag)[0]) in p.stdout.strip().splitlines()[-3:]   # the launch's last lines
    # rmfc score finds the vehicles by itself: a fleet's root or one vehicle's bag, no --namespace
    for where, found in ((root, ["/uav1", "/uav2", "/uav3"]), (root / "uav2", ["/uav2"])):
        p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", "--json", str(where)],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
        rows = json.loads(p.stdout)
        assert [r["namespace"] for r in rows] == found and all(r["ise"] == solo["ise"] for r in rows)
    # and rmfc plot draws each of them
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "plot", str(root), "--out", str(tmp_path / "plots")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert {f"disturbance_uav{k}.png" for k in (1, 2, 3)} <= {f.name for f in (tmp_path / "plots").iterdir()}
    # one /tf tree holds every vehicle's frames, each under its prefix (read with rosbags)
    from rosbags.highlevel import AnyReader
    with AnyReader([root / "uav2"]) as reader:
        conns = [c for c in reader.connections if c.topic == "/tf"]
        frames = {(m.transforms[0].header.frame_id, m.transforms[0].child_frame_id)
                  for m in (reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(connections=conns))}
    assert frames == {(f"uav{k}/odom", f"uav{k}/base_link") for k in (1, 2, 3)}
    # the fleet's Foxglove layout and RViz config show what the fleet's bags hold
    from test_viz import layout_in_bags, rviz_in_bags
    config = Path(__file__).resolve().parent.parent / "config"
    bags = [root / f"uav{k}" for k in (1, 2, 3)]
    layout_in_bags(json.loads((config / "foxglove" / "rmfc_fleet.json").read_text()), bags)
    rviz_in_bags(yaml.safe_load((config / "rviz" / "rmfc_fleet.rviz").read_text()), bags)


@pytest.mark.wallclock
def test_a_fleet_file_flies_three_different_vehicles_each_as_alone_and_replays_as_one(
        colcon_install, domain, tmp_path):
    """config/fleets/mixed.yaml: an AR.Drone on the square under R-MFC, a Crazyflie on the
    figure-eight under INDI, an F450 on the circle under BS (a fourth disabled), on one
    clock; each bag scores as that flight alone, /tf_static places each odom frame at its
    initial position, and `rmfc replay` sends the fleet's directory as one flight."""
    from rosbags.highlevel import AnyReader

    from rmfc_ros.ros.replay import raw_messages
    _, env = colcon_install
    root = tmp_path / "fleet"
    p = subprocess.run(["ros2", "launch", "rmfc_ros", "fleet.launch.py", "fleet:=mixed", "scenario:=wind",
                        "duration:=3.0", f"bag:={root}"],
                       env={**env, "ROS_DOMAIN_ID": str(domain)}, capture_output=True, text=True, timeout=300)
    out = p.stdout + p.stderr
    assert p.returncode == 0 and "fleet of 3 complete" in out, out[-3000:]
    assert sorted(d.name for d in root.iterdir()) == ["uav1", "uav2", "uav3"]
    members = {"uav1": ("ardrone", "rmfc", "square", (0, 0, 0)), "uav2": ("crazyflie", "se3", "figure8", (3, 0, 0)),
               "uav3": ("f450", "bs", "circle", (0, 3, 0))}
    for name, (vehicle, law, trajectory, _) in members.items():
        alone = tmp_path / f"alone-{name}"
        assert run_stack(Flight(scenario="wind", controller=law, vehicle=vehicle, trajectory=trajectory,
                                duration=3.0), alone)["done"]
        s, solo = score_bag(root / name, namespace=f"/{name}"), score_bag(alone)
        assert s["complete"] and s["samples"] == 301 and (s["ise"], s["isci"]) == (solo["ise"], solo["isci"]), name
    with AnyReader([root / "uav2"]) as reader:
        conns = [c for c in reader.connections if c.topic == "/tf_static"]
        placed = {t.child_frame_id: (t.header.frame_id, (t.transform.translation.x, t.transform.translation.y,
                                                         t.transform.translation.z))
                  for c, _, raw in reader.messages(connections=conns)
                  for t in reader.deserialize(raw, c.msgtype).transforms}
    assert placed == {f"{n}/odom": ("world", m[3]) for n, m in members.items()}
    # the fleet's directory replays as one flight: each vehicle's topics, /clock once
    msgs = raw_messages([root / n for n in members])
    topics = [t for _, t, _, _ in msgs]
    assert topics.count("/clock") == 301 and all(topics.count(f"/{n}/odom") == 301 for n in members)
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "replay", str(root), "--rate", "0", "--wait", "0"],
                       capture_output=True, text=True, timeout=120, env={**os.environ, "ROS_DOMAIN_ID": str(domain)})
    assert p.returncode == 0 and f"replayed {len(msgs)} messages" in p.stdout and "of 3 vehicles' bags" in p.stdout, \
        p.stdout + p.stderr
