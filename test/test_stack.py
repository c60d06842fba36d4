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
"""Launch-free integration tests: real rclpy nodes on real executors, real MCAP bags."""
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.odometry import odom_from_state
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.experiments.closed_loop import simulate
from rmfc_ros.experiments.score import bag_series, score_bag
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.lifetime import close_nodes
from rmfc_ros.ros.qos import LOOP_QOS
from rmfc_ros.stack.inprocess import run_stack


@pytest.fixture(scope="module")
def rmfc_bag(tmp_path_factory):
    bag = tmp_path_factory.mktemp("bags") / "basic-rmfc"
    info = run_stack(Flight(), bag)
    assert info["done"] and info["deadline_misses"] == 0
    return bag


def test_lockstep_run_reproduces_headless(rmfc_bag):
    s = bag_series(rmfc_bag)
    log = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"))
    assert len(s["t"]) == len(log.t) == 4001
    np.testing.assert_allclose(s["q_true"], log.q_true, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["cmd"], log.cmd, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["estimate"], log.estimate, atol=1e-9, rtol=0)


@pytest.mark.parametrize("scenario, controller, executor", [("wind", "bs", "events"), ("uncertainty", "mfc", "single")])
def test_short_lockstep_runs_reproduce_headless_on_either_executor(tmp_path, scenario, controller, executor):
    bag = tmp_path / f"{scenario}-{controller}"
    info = run_stack(Flight(scenario=scenario, controller=controller, duration=12.0), bag, executor=executor)
    assert info["done"]
    s = bag_series(bag)
    log = simulate(load_scenario(scenario), ControlOptions(controller=controller), duration=12.0)
    np.testing.assert_allclose(s["q_true"], log.q_true, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["cmd"], log.cmd, atol=1e-9, rtol=0)


def test_an_rclpy_without_the_events_executor_falls_back_to_single(monkeypatch, capsys):
    from rclpy.executors import SingleThreadedExecutor

    from rmfc_ros.ros.lifetime import make_executor
    monkeypatch.setitem(sys.modules, "rclpy.experimental", None)   # import fails as on an older rclpy
    monkeypatch.delenv("RMFC_EXECUTOR", raising=False)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        assert isinstance(make_executor(ctx), SingleThreadedExecutor)
    finally:
        rclpy.shutdown(context=ctx)
    assert "no EventsExecutor" in capsys.readouterr().err


def test_an_unknown_executor_is_a_clear_error_that_leaves_no_bag(tmp_path):
    env = {**os.environ, "RMFC_EXECUTOR": "multi"}
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "run", "--bag", str(tmp_path / "b")],
                       capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert "executor 'multi' must be one of" in p.stderr
    assert not (tmp_path / "b").exists()


def test_independent_readers_open_the_bag(rmfc_bag):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    with AnyReader([rmfc_bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        topics = {c.topic for c in reader.connections}
        assert {"/clock", "/odom", "/ground_truth/odom", "/reference", "/disturbance",
                "/cmd_wrench", "/ground_truth/disturbance"} <= topics
        odom = [c for c in reader.connections if c.topic == "/odom"]
        stamps, truth, ref = [], {}, {}
        for conn, t, raw in reader.messages(connections=odom):
            msg = reader.deserialize(raw, conn.msgtype)
            stamps.append(msg.header.stamp.sec * 10 ** 9 + msg.header.stamp.nanosec)
        wanted = [c for c in reader.connections if c.topic in ("/ground_truth/odom", "/reference")]
        for conn, t, raw in reader.messages(connections=wanted):
            msg = reader.deserialize(raw, conn.msgtype)
            ns = msg.header.stamp.sec * 10 ** 9 + msg.header.stamp.nanosec
            if conn.topic == "/reference":
                tr = msg.points[0].transforms[0].translation
                ref[ns] = (tr.x, tr.y, tr.z)
            else:
                p = msg.pose.pose.position
                truth[ns] = (p.x, p.y, p.z)
    assert len(stamps) == 4001 and np.all(np.diff(stamps) == 10_000_000)
    ks = sorted(truth)
    e = np.array([truth[k] for k in ks]) - np.array([ref[k] for k in ks])
    t = np.array(ks) * 1e-9
    y = np.sum(e * e, axis=1)
    ise = float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))
    assert ise == pytest.approx(score_bag(rmfc_bag)["ise"], rel=1e-12)

    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    mcap_file = next(rmfc_bag.glob("*.mcap"))
    with open(mcap_file, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        n = sum(1 for _ in reader.iter_decoded_messages(topics=["/odom"]))
        assert n == 4001
        assert "rosbag2" in {m.name for m in reader.iter_metadata()}


def test_score_command_matches_and_refuses_non_bags(rmfc_bag, tmp_path):
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", "--json", str(rmfc_bag)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)[0]["ise"] == pytest.approx(score_bag(rmfc_bag)["ise"], rel=1e-12)
    (tmp_path / "x.mcap").write_bytes(b"not an mcap file")
    for bad in (tmp_path / "nothing", tmp_path / "x.mcap"):
        p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", str(bad)],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 2 and "not" in p.stderr and "Traceback" not in p.stderr


def _spin_until(ex, cond, timeout=10.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not cond():
        ex.spin_once(timeout_sec=0.05)
    return cond()


def test_a_refilled_message_equals_a_freshly_built_one():
    """The nodes keep one message per topic and refill it every period (messages.py)."""
    a = odom_from_state(0.1, [1.0, 2.0, 3.0], [0.1, -0.2, 0.3], [0.5, 0.0, -0.5], [0.0, 0.1, 0.2])
    b = odom_from_state(0.2, [-1.0, 0.0, 2.0], [0.0, 0.2, -0.3], [0.1, 0.2, 0.3], [0.3, 0.0, 0.0])
    traj = SquareTrajectory()
    kept = (M.odom_msg(a, 10), M.reference_msg(traj.sample(1.0), 10), M.accel_msg(np.ones(6), 10),
            M.wrench_msg(np.ones(4), 10))
    assert M.odom_msg(b, 20, out=kept[0]) == M.odom_msg(b, 20)
    assert M.reference_msg(traj.sample(7.3), 20, out=kept[1]) == M.reference_msg(traj.sample(7.3), 20)
    assert M.accel_msg(np.arange(6.0), 20, out=kept[2]) == M.accel_msg(np.arange(6.0), 20)
    assert M.wrench_msg([4.0, 0.1, 0.2, 0.3], 20, out=kept[3]) == M.wrench_msg([4.0, 0.1, 0.2, 0.3], 20)
    assert M.clock_msg(3_000_000_007, out=M.clock_msg(5)) == M.clock_msg(3_000_000_007)


def test_controller_node_alone_answers_its_inputs():
    from geometry_msgs.msg import AccelStamped, WrenchStamped
    from nav_msgs.msg import Odometry
    from trajectory_msgs.msg import MultiDOFJointTrajectory

    from rmfc_ros.ros.nodes.controller_node import ControllerNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex, nodes = None, []
    try:
        node = ControllerNode(context=ctx)
        feeder = rclpy.create_node("feeder", context=ctx)
        nodes += [node, feeder]
        got = []
        feeder.create_subscription(WrenchStamped, "cmd_wrench", got.append, LOOP_QOS)
        pubs = [feeder.create_publisher(Odometry, "odom", LOOP_QOS),
                feeder.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS),
                feeder.create_publisher(AccelStamped, "disturbance", LOOP_QOS)]
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        ex.add_node(feeder)
        assert _spin_until(ex, lambda: all(p.get_subscription_count() >= 1 for p in pubs))
        ns = 1_230_000_000
        odom = odom_from_state(ns * 1e-9, (0.1, 0.0, 1.0), (0.02, -0.01, 0.0), (0.1, 0, 0), (0, 0, 0))
        pubs[0].publish(M.odom_msg(odom, ns))
        pubs[1].publish(M.reference_msg(SquareTrajectory().sample(ns * 1e-9), ns))
        pubs[2].publish(M.accel_msg(np.zeros(6), ns))
        assert _spin_until(ex, lambda: got)
        assert M.to_ns(got[0].header.stamp) == ns
        assert np.all(np.isfinite(M.wrench_from_msg(got[0])))
        # a NaN odometry is rejected: no command, counted
        bad = M.odom_msg(odom, ns + 10_000_000)
        bad.pose.pose.position.x = float("nan")
        pubs[0].publish(bad)
        pubs[1].publish(M.reference_msg(SquareTrajectory().sample(1.24), ns + 10_000_000))
        pubs[2].publish(M.accel_msg(np.zeros(6), ns + 10_000_000))
        assert _spin_until(ex, lambda: node.rejected == 1)
        assert len(got) == 1
    finally:
        close_nodes(ex, nodes, ctx)


def test_recorder_on_odometry_alone_holds_a_bounded_few_and_loses_none_at_close(tmp_path):
    """The recorder writes a sample's messages when its cmd_wrench arrives; a source with
    no cmd_wrench (a vehicle's odometry alone) must still reach the disk as it goes."""
    from nav_msgs.msg import Odometry
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from rmfc_ros.bag.record import FLUSH_AT
    from rmfc_ros.ros.nodes.recorder_node import RecorderNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    bag = tmp_path / "odom-only"
    ex, nodes = None, []
    try:
        node = RecorderNode(context=ctx, parameter_overrides=[Parameter("bag", value=str(bag))])
        feeder = rclpy.create_node("feeder", context=ctx)
        nodes += [node, feeder]
        pub = feeder.create_publisher(Odometry, "odom", LOOP_QOS)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        ex.add_node(feeder)
        # matched on both sides: a reliable volatile reader gets nothing sent before its match
        assert _spin_until(ex, lambda: pub.get_subscription_count() >= 1
                           and node.seen_publishers.get("/odom", [0, set(), 0])[2] >= 1)
        n = 2 * FLUSH_AT + 5
        for k in range(n):
            ns = k * 10_000_000
            pub.publish(M.odom_msg(odom_from_state(ns * 1e-9, (0, 0, k), (0, 0, 0), (0, 0, 0), (0, 0, 0)), ns))
        # the recorder's own statuses share the held batch: the odometry written is all
        # but fewer than FLUSH_AT of it, whatever else came in between
        assert _spin_until(ex, lambda: node.count("/odom") > n - FLUSH_AT)
        _spin_until(ex, lambda: False, timeout=0.5)   # the last few come in ...
        assert n - FLUSH_AT < node.count("/odom") < n    # ... and are held, fewer than FLUSH_AT ...
    finally:                                   # ... and written at close
        close_nodes(ex, nodes, ctx)
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        z = [reader.deserialize(raw, c.msgtype).pose.pose.position.z
             for c, _, raw in reader.messages(connections=[c for c in reader.connections if c.topic == "/odom"])]
    assert z == [float(k) for k in range(n)]


def test_parameters_out_of_range_are_refused():
    from rmfc_ros.ros.nodes.controller_node import ControllerNode
    from sim_node.plant_node import PlantNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        with pytest.raises(ValueError, match="window_position"):
            ControllerNode(context=ctx, parameter_overrides=[Parameter("window_position", value=1000)])
        with pytest.raises(ValueError, match="unknown scenario"):
            PlantNode(context=ctx, parameter_overrides=[Parameter("scenario", value="mars")])
        node = ControllerNode(context=ctx)
        r = node.set_parameters([Parameter("command_filter_wn", value=-5.0)])[0]
        assert not r.successful
        r = node.set_parameters([Parameter("controller", value="bs")])[0]
        assert not r.successful and "fixed for the run" in r.reason
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


@pytest.mark.parametrize("arg, message", [
    ("duration:=20", "duration must be a floating-point number (write 20.0, not 20)"),
    ("duration:=-1.0", "parameter duration"),
    ("scenario:=mars", "unknown scenario"),
])
def test_a_node_started_with_a_bad_parameter_exits_2_in_one_line(arg, message):
    from rmfc_ros.stack.processes import node_executable
    p = subprocess.run([node_executable("plant_node"), "--ros-args", "-p", arg],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert message in p.stderr and "Traceback" not in p.stderr


def test_run_across_processes_reproduces_headless_sample_by_sample(tmp_path):
    """Each node its own OS process, lockstep: every sample is the headless flight's, and
    the recorder, stopped by SIGINT, closed its bag. 10 s: the 40 s flight checked sample by
    sample is the one-process one (test_lockstep_run_reproduces_headless)."""
    from rmfc_ros.stack.processes import run_processes
    bag = tmp_path / "basic-rmfc-processes"
    info = run_processes(Flight(duration=10.0), bag)
    assert info["done"], info
    assert not score_bag(bag)["truncated"]
    s = bag_series(bag)
    log = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"), duration=10.0)
    assert len(s["t"]) == len(log.t) == 1001
    np.testing.assert_allclose(s["q_true"], log.q_true, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["cmd"], log.cmd, atol=1e-9, rtol=0)


@pytest.mark.wallclock
@pytest.mark.parametrize("processes", [False, True], ids=["one-process", "processes"])
def test_realtime_mode_steps_on_the_wall_clock_and_every_sample_is_answered(tmp_path, processes):
    from rmfc_ros.stack.processes import run_processes
    run = run_processes if processes else run_stack
    # the control stack alone: viz_node's sixth process takes a share of the two cores
    # (with it, 45 of 301 commands came after their next tick across processes; README Speed)
    # across processes at SCHED_FIFO, as a realtime flight beside other work flies
    # (test_realtime.py); in this process at normal priority: the test runner's own threads
    # would go to FIFO with the flight's
    info = run(Flight(duration=3.0, mode="realtime", viz=False, realtime_priority=20 if processes else 0),
               tmp_path / "rt")
    assert info["done"] and info["steps"] == 300
    ticks = np.array(info["publish_times"])
    # the plant advanced by its 100 Hz timer, not as fast as the loop could go. When the VM
    # stalls, the timer drops the periods the stall swallowed instead of bursting to catch
    # up (measured: 4000 ticks took 42.4 s while a bare timer had 112 late periods), so
    # stalls only lengthen the flight: the median period is the timer's, and the flight
    # is never shorter than its 299 periods.
    assert np.median(np.diff(ticks)) == pytest.approx(0.01, abs=5e-4)
    assert ticks[-1] - ticks[0] >= 0.98 * 2.99
    # across processes too the flight starts only once every node is matched, so the
    # controller answered (nearly) every sample from the first, nearly all within the period
    lat = np.array(info["latencies"])
    assert len(lat) >= 0.9 * 301 and np.all(lat > 0)
    assert info["late_commands"] <= 0.1 * 301
    assert score_bag(tmp_path / "rt")["ise"] < 1e-3


@pytest.mark.wallclock
def test_realtime_latency_counts_a_command_that_comes_after_the_next_tick():
    """A late command is still charged to the sample it answers, and counted as late."""
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry

    from sim_node.plant_node import PlantNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex, nodes = None, []
    try:
        plant = PlantNode(context=ctx, parameter_overrides=[
            Parameter("mode", value="realtime"), Parameter("duration", value=0.5),
            Parameter("start_settle", value=0.1)])
        slow = rclpy.create_node("slow_controller", context=ctx)
        nodes += [plant, slow]
        pub = slow.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
        waiting = []      # (wall time it came, stamp) of each odom not yet answered

        def answer_late():    # each odom answered 25 ms after it came: two ticks late
            while waiting and time.monotonic() - waiting[0][0] >= 0.025:
                _, stamp = waiting.pop(0)
                pub.publish(M.wrench_msg(plant.sim.last_cmd, M.to_ns(stamp)))
        slow.create_subscription(Odometry, "odom", lambda m: waiting.append((time.monotonic(), m.header.stamp)),
                                 LOOP_QOS)
        slow.create_timer(0.001, answer_late)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(plant)
        ex.add_node(slow)
        assert _spin_until(ex, lambda: plant.done, timeout=20.0)
        info = plant.timing()
    finally:
        close_nodes(ex, nodes, ctx)
    lat = np.array(info["latencies"])
    assert len(lat) >= 40                        # of 51 samples; the last ones end with the flight
    assert np.median(lat) >= 0.025               # measured from each sample's own odom
    # every one came after the next tick but the first, which sample 0 waits for
    assert info["late_commands"] == len(lat) - 1


def test_nodes_load_their_params_files():
    from rmfc_ros.core.paths import config_dir
    from rmfc_ros.ros.nodes.controller_node import ControllerNode
    from sim_node.plant_node import PlantNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=["--ros-args", "--params-file", str(config_dir() / "plant.yaml"),
                                  "--params-file", str(config_dir() / "controller.yaml"),
                                  "-p", "controller:=mfc", "-p", "scenario:=wind"])
    try:
        plant = PlantNode(context=ctx)
        ctrl = ControllerNode(context=ctx)
        assert plant.get_parameter("step_timeout").value == 2.0
        assert plant.get_parameter("scenario").value == "wind"      # -p overrides the file
        assert ctrl.get_parameter("controller").value == "mfc"
        assert ctrl.get_parameter("window_position").value == 31
        assert type(ctrl.ctrl).__name__ == "MFC"
    finally:
        rclpy.shutdown(context=ctx)


def test_a_diverging_run_ends_quickly_and_says_so(tmp_path):
    import yaml
    # the literal estimator with kappa = 0 is unstable (docs/paper/READING.md): the run must end, not
    # hang. A gate refuses what the divergence produces (the estimator its own estimate
    # beyond limits.max_disturbance, or the controller odometry faster than
    # limits.max_speed), no command comes, and the plant's failsafe ends the run.
    gains = tmp_path / "g.yaml"
    gains.write_text(yaml.safe_dump({"rmfc": {"kappa": [0.0] * 6}}))
    t0 = time.monotonic()
    info = run_stack(Flight(options={"estimator_mode": "literal"}, gains_file=str(gains)), tmp_path / "div",
                     wall_timeout=120)
    assert not info["done"] and "failsafe" in info["error"]
    assert time.monotonic() - t0 < 60
    refused = score_bag(tmp_path / "div")["rejected"]
    reasons = {f"{node}: {why}" for node, counts in refused.items() for why in counts}
    assert reasons & {"/estimator_node: disturbance (own output): estimate out of bounds",
                      "/controller_node: odom: speed out of bounds"}, reasons
    assert score_bag(tmp_path / "div")["t_end"] < 40.0     # the bag holds the run up to the end


def test_a_bag_cut_short_reads_up_to_its_last_chunk(rmfc_bag, tmp_path):
    """What a recorder killed outright leaves: no summary, no footer, a cut chunk."""
    from rmfc_ros.bag.mcap_io import bag_messages
    whole = next(rmfc_bag.glob("*.mcap")).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(whole[: int(len(whole) * 0.6)])
    truncated = []
    msgs = bag_messages(cut, truncated=truncated)
    stamps = [t for t, topic, _, _ in msgs if topic == "/odom"]
    assert truncated and 1000 < len(stamps) < 4001
    assert stamps == [M.step_ns(k, 0.01) for k in range(len(stamps))]   # a clean prefix
    s = score_bag(cut)
    assert s["truncated"] and s["t_end"] < 40.0


STALLED_TEARDOWN = """
import re, sys
from rclpy.node import Node
from rmfc_ros.ros.lifetime import run_node

class Stalled(Node):
    def __init__(self):
        super().__init__("stalled")
        self.done = True          # its flight is over at once: straight to the teardown

    def destroy_node(self):
        # holds the GIL for ages, as Fast DDS's rmw_destroy_node was seen to, spinning
        re.match(r"(a+)+$", "a" * 64 + "b")

sys.exit(run_node(Stalled))
"""


def test_a_teardown_that_stalls_holding_the_gil_still_ends_the_process(domain):
    """A node whose middleware teardown spins with the GIL held (no Python thread can run:
    the teardown's own timer neither) exits within seconds, saying where it stood; it
    spun at 100 % of a core for minutes, orphaned, after its launch was gone."""
    p = subprocess.Popen([sys.executable, "-c", STALLED_TEARDOWN], stderr=subprocess.PIPE, text=True)
    try:
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 1 and "Timeout" in err and "destroy_node" in err, err


@pytest.mark.wallclock
def test_a_node_that_ignores_sigint_is_killed_after_the_shutdown_timeout(capfd):
    from rmfc_ros.stack.processes import stop_processes
    stubborn = subprocess.Popen([sys.executable, "-c", "import signal, time\n"
                                 "signal.signal(signal.SIGINT, signal.SIG_IGN)\nprint('up', flush=True)\n"
                                 "time.sleep(60)"], stdout=subprocess.PIPE, text=True)
    # SIGINT's default handler set explicitly: a child of a non-interactive shell's
    # background job inherits SIGINT ignored (as `make test &` runs it)
    polite = subprocess.Popen([sys.executable, "-c", "import signal, time\n"
                               "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
                               "print('up', flush=True)\ntime.sleep(60)"], stdout=subprocess.PIPE, text=True)
    for p in (stubborn, polite):
        assert p.stdout.readline().strip() == "up"
    t0 = time.monotonic()
    killed = stop_processes({"stubborn": stubborn, "polite": polite}, timeout=1.0)
    assert killed == ["stubborn"] and 1.0 <= time.monotonic() - t0 < 3.0
    assert stubborn.returncode == -9 and polite.returncode != 0 and polite.returncode != -9
    assert "stubborn did not exit within 1 s of SIGINT: killed" in capfd.readouterr().err


def test_a_signal_after_a_node_ended_cannot_kill_its_exit():
    """A second Ctrl-C that came while a node was exiting killed it (exit -2, not its own
    exit code): CPython's finalization puts SIG_DFL back where a Python handler was. Once
    run_node has ended, the node ignores SIGINT and SIGTERM, so its exit code stands."""
    code = ("import os, signal, sys\n"
            "from rclpy.node import Node\n"
            "from rmfc_ros.ros.lifetime import run_node\n"
            "class Done(Node):\n"
            "    done, failed = True, 'the flight failed'\n"
            "    def __init__(self):\n"
            "        super().__init__('done_node')\n"
            "rc = run_node(Done)\n"
            "print(*(signal.getsignal(s) is signal.SIG_IGN for s in (signal.SIGINT, signal.SIGTERM)))\n"
            "os.kill(os.getpid(), signal.SIGINT)\n"
            "sys.exit(rc)\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and p.stdout.split() == ["True", "True"], p.stdout + p.stderr


def test_a_clock_qos_override_stays_on_the_clock_subscription():
    """rclpy writes qos_overrides into the profile it is handed: with the shared LOOP_QOS,
    one realtime run in a process made every later endpoint best effort (a plant then
    never heard recorder/progress)."""
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.qos import ReliabilityPolicy

    from rmfc_ros.ros.qos import CLOCK_RELIABILITY_PARAMETER, LOOP_QOS, clock_subscription
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("qos_check", context=ctx,
                                 parameter_overrides=[Parameter(CLOCK_RELIABILITY_PARAMETER, value="best_effort")])
        sub = clock_subscription(node, lambda m: None)
        assert sub.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
        assert LOOP_QOS.reliability == ReliabilityPolicy.RELIABLE
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
