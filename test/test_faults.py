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
"""Faults and attacks (README "Faults and bad input"): a real rclpy attacker node on the
test's domain against the node executables started as `rmfc run --processes` starts
them, real signals to real processes, bags read back from disk."""
import math
import os
import re
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros.bag.mcap_io import read_bag
from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories import load_trajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments.closed_loop import simulate
from rmfc_ros.experiments.score import bag_series, score_bag
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.lifetime import TEARDOWN_TIMEOUT, close_nodes
from rmfc_ros.ros.qos import HEALTH_QOS, LATCHED_MANY_QOS, LOOP_QOS
from rmfc_ros.stack.params import node_params
from rmfc_ros.stack.processes import run_processes
from sim_node.plant_node import CLOSE_WAIT

# [s] a lockstep attack's flight: long enough in wall time for an attacker's endpoints
# made in flight to be discovered and matched by every node (a 6 s lockstep flight was
# over in 1.4 s of wall time, and its spoofs went out after the end)
DURATION = 20.0
RT_DURATION = 6.0    # [s] a realtime attack's flight (wall time)
# the gate tests: what the gates and the command source lock hold with the deny policy off
# (by default a foreign publisher on a loop topic ends the run: test_deny_*)
WARN = {"foreign_publishers": "warn"}


def clean_ise(scenario="basic", controller="rmfc", duration=DURATION):
    """The same flight headless: lockstep through ROS equals it to 1e-9 (test_stack)."""
    return simulate(load_scenario(scenario), ControlOptions(controller=controller), duration=duration).ise()


class Attacker:
    """A separate rclpy node on the domain, spun in its own thread while a run flies."""

    def __init__(self):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node("attacker", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.odom = []            # (wall time, msg) of every odom heard
        self.node.create_subscription(Odometry, "odom", lambda m: self.odom.append((time.monotonic(), m)), LOOP_QOS)
        self.links = {}           # node name -> {"sub /topic": "endpoints matched", ...} of its last status
        # deep, as the plant reads it: depth 1 of a keyless topic keeps one sample of a burst
        # from several nodes, and the attacker went a whole flight without the controller's
        self.node.create_subscription(DiagnosticArray, "diagnostics", self._on_status, LATCHED_MANY_QOS)
        self._stop = False
        self.flight, self.flight_over = {}, lambda: False      # fly() sets them: the run's result, has it ended
        self.stack = {}           # fly() sets it: node name -> process of the stack
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        while not self._stop and self.ctx.ok():
            self.ex.spin_once(timeout_sec=0.01)

    def _on_status(self, msg):
        for st in msg.status:
            self.links[st.name] = {kv.key: kv.value for kv in st.values}

    def sim_time(self) -> float:
        return M.to_ns(self.odom[-1][1].header.stamp) * 1e-9 if self.odom else -1.0

    def wait_for_time(self, t: float, timeout: float = 60.0) -> None:
        end = time.monotonic() + timeout
        while self.sim_time() < t:
            assert time.monotonic() < end, f"the flight never reached t={t} ({len(self.odom)} odom heard)"
            assert not self.flight_over(), f"the flight ended at t={self.sim_time():.2f} s, before t={t}: " \
                                           f"{self.flight.get('failed') or self.flight}"
            time.sleep(0.002)

    def matched(self, pub, timeout: float = 5.0, by=None) -> None:
        """Wait until `pub` is matched with every subscriber the graph shows on its topic,
        and every stack node subscribed to it says (its diagnostics: "sub /topic": endpoints,
        fewest matched publishers) that it matched `pub` too: DDS matches the two sides
        each on its own, and a reader drops what an unmatched writer sends (a spoof reached
        neither node on a loaded machine). Discovery of a new endpoint takes a few hundred
        ms, a lockstep second of flight less. by: the stack nodes to wait for (None: all)."""
        topic, end = pub.topic_name, time.monotonic() + timeout
        # every node of the stack that sends a status (all but viz_node) must have been heard,
        # and each whose status reports the topic must have matched `pub`: the graph's list
        # of readers may not name a node yet, and skipping it let a spoof go to no node
        stack = {f"/{n}" for n in self.stack if n != "viz_node"}
        if by is not None:
            stack &= set(by)
        while True:
            need = self.node.count_publishers(topic)
            behind = sorted(n for n in stack if n not in self.links
                            or int(self.links[n].get(f"sub {topic}", f"0 {need}").split()[1]) < need)
            if pub.get_subscription_count() >= self.node.count_subscribers(topic) and not behind:
                return
            assert time.monotonic() < end, f"{topic}: never matched (by {behind or 'the attacker'})"
            assert not self.flight_over(), f"{topic}: the flight ended before the attacker matched its readers"
            time.sleep(0.002)

    def close(self):
        self._stop = True
        self._thread.join(timeout=5)
        close_nodes(self.ex, [self.node], self.ctx)   # gone from the graph before the next test


def fly(tmp_path, attack, mode="lockstep", scenario="basic", controller="rmfc", duration=None,
        plant_params=None):
    """run_processes in a thread, attack(attacker, procs) in this one; (info, bag)."""
    bag = tmp_path / "bag"
    procs, result = {}, {}
    duration = duration or (DURATION if mode == "lockstep" else RT_DURATION)
    # realtime without viz_node: its sixth process on two cores makes commands late (README)
    flight = Flight(scenario=scenario, controller=controller, duration=duration, mode=mode, viz=mode != "realtime",
                    realtime_priority=20 if mode == "realtime" else 0)
    # the attacker is a peer from sample 0: the plant waits for its odom subscription too
    # (with viz_node's, which the stack does not wait for). Unwaited, a loaded machine's
    # discovery missed it for a whole 6 s flight (3.8 s of wall time): it heard no odom
    stack_subs = dict(node_params(flight, bag))["plant_node"]["wait_for_subscribers"]
    plant_params = {"wait_for_subscribers": stack_subs + flight.viz + 1, **(plant_params or {})}
    t = threading.Thread(target=lambda: result.update(run_processes(
        flight, bag, wall_timeout=120, plant_params=plant_params, procs=procs)))
    atk = Attacker()
    atk.flight, atk.flight_over, atk.stack = result, lambda: not t.is_alive(), procs
    try:
        t.start()
        attack(atk, procs)
        t.join(timeout=150)
        assert not t.is_alive()
    finally:
        atk.close()
    return result, bag


# realtime attacks that are not about the command timeout: on two cores the controller of
# a realtime flight across processes now and then misses 0.2 s (a fresh-clone run failed
# safe at t = 0.24 s and 0.67 s, alone, before any attack); 1 s keeps the failsafe for a
# stall the test makes, as test_ros_route's realtime flight does
RT_TOLERANT = {"command_timeout": 1.0}


def gates_held(s: dict, also=()) -> None:
    """A gate test's run (foreign_publishers warn) flew to its end, and its bag is INCOMPLETE
    only because it names the attacker's publisher beside the stack's (rmfc score), or for
    a problem the attack itself brings (`also`: words of the problem)."""
    allowed = ("publishers at once", "no status of its own", *also)
    others = [p for p in s["problems"] if not any(a in p for a in allowed)]
    assert s["outcome"] == "completed" and not others and not s["complete"], s["problems"]


def spoof_next_odom(atk, change, times: int, gap: float) -> None:
    """From t = 1 s, `times` times: the last odom heard, stamped for the next sample and
    changed by change(msg), published on odom `gap` s apart. The publisher is matched
    first, so every spoof reaches both nodes (a fixed sleep did not on a loaded machine)."""
    atk.wait_for_time(1.0)
    pub = atk.node.create_publisher(Odometry, "odom", LOOP_QOS)
    atk.matched(pub)
    for _ in range(times):
        m = atk.odom[-1][1]
        M.set_stamp(m.header.stamp, M.to_ns(m.header.stamp) + 10_000_000)
        change(m)
        pub.publish(m)
        time.sleep(gap)


def plant_log(bag) -> str:
    return (bag.parent / (bag.name + ".logs") / "plant_node.log").read_text()


def all_values(msg) -> list[float]:
    """Every float of a wrench, accel, odometry or reference message."""
    kind = type(msg).__name__       # the bag reader's classes are built from the bag's schemas
    if kind == "WrenchStamped":
        w = msg.wrench
        return [w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z]
    if kind == "AccelStamped":
        a = msg.accel
        return [a.linear.x, a.linear.y, a.linear.z, a.angular.x, a.angular.y, a.angular.z]
    if kind == "Odometry":
        p, q, v, w = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist.linear, msg.twist.twist.angular
        return [p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z]
    pt = msg.points[0]
    tr = pt.transforms[0].translation
    return [tr.x, tr.y, tr.z, pt.velocities[0].linear.x, pt.accelerations[0].linear.x]


def kill_controller_at(t: float, marks: dict):
    """An attack: kill -9 the controller at sim time t [s], then wait for the plant to exit.
    marks: kill_t (sim time), kill and exit (monotonic), exit_wall (epoch, as log stamps)."""
    def attack(atk, procs):
        atk.wait_for_time(t)
        procs["controller_node"].kill()
        marks["kill_t"], marks["kill"] = atk.sim_time(), time.monotonic()
        while procs["plant_node"].poll() is None:
            time.sleep(0.01)
        marks["exit"], marks["exit_wall"] = time.monotonic(), time.time()
    return attack


@pytest.mark.wallclock
def test_controller_killed_in_realtime_gives_a_failsafe_and_a_failed_run(tmp_path):
    """kill -9 of the controller: failsafe within command_timeout, the plant exits
    non-zero within 1 s after it, and the vehicle stays slow from then on."""
    marks = {}
    info, bag = fly(tmp_path, kill_controller_at(3.0, marks), mode="realtime", duration=20.0)
    assert info["plant_rc"] not in (0, None)
    s = score_bag(bag)
    assert not s["complete"] and s["outcome"] == "failed" and "failsafe" in s["reason"]
    t_fs = float(s["failsafe_t"])
    assert marks["kill_t"] <= t_fs <= marks["kill_t"] + 0.2 + 0.05      # command_timeout 0.2 s
    # the plant exits within what its ending allows after the failsafe: flying it for
    # failsafe_duration (0.5 s), flushing (CLOSE_WAIT) and the bounded teardown
    # (TEARDOWN_TIMEOUT), and 0.2 s for the interpreter to exit: 1.25 s (a fresh-clone run
    # took 1.13 s, its plant overrunning 30 ticks as the node processes started). The
    # failsafe's wall time is its log line's stamp. (The kill itself stalled the plant's
    # next tick by 1.0 s in one run: README "Faults and bad input".)
    line = next(ln for ln in plant_log(bag).splitlines() if "FAILSAFE" in ln)
    failsafe_wall = float(line.split("] [", 1)[1].split("]", 1)[0])
    assert marks["exit_wall"] - failsafe_wall <= 0.5 + CLOSE_WAIT + TEARDOWN_TIMEOUT + 0.2, plant_log(bag)
    truth = read_bag(bag, topics=["/ground_truth/odom"])["/ground_truth/odom"]
    after = [m for _, m in truth if M.to_ns(m.header.stamp) * 1e-9 >= t_fs]
    assert len(after) >= 40
    speeds = [math.hypot(*M.generalized_from_msg(m)[1][:3]) for m in after]
    assert max(speeds) < 2.0
    assert "FAILSAFE" in plant_log(bag)


def test_a_future_stamped_odom_is_ignored(tmp_path):
    def attack(atk, procs):
        atk.wait_for_time(1.0)     # joins the flight (a plant refuses to start beside a second odom source)
        pub = atk.node.create_publisher(Odometry, "odom", LOOP_QOS)
        atk.matched(pub)
        atk.wait_for_time(2.0)
        m = atk.odom[-1][1]
        ns = M.to_ns(m.header.stamp) + 1000 * 10 ** 9
        M.set_stamp(m.header.stamp, ns)
        pub.publish(m)

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    s = score_bag(bag)
    assert info["done"]
    gates_held(s)
    assert s["ise"] == pytest.approx(clean_ise(), rel=0.10)
    for node in ("/estimator_node", "/controller_node"):
        assert s["rejected"].get(node, {}).get("odom: stamp ahead of the clock") == 1, s["rejected"]


def test_one_clock_tick_far_ahead_is_refused_by_every_node_and_never_latched(tmp_path):
    """One /clock at t + 1000 s: rclpy's time source took it, the trajectory node latched
    it and refused every real tick after it, and the flight failed safe. Gates only (warn):
    by default the second /clock publisher ends the run as well."""
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        pub = atk.node.create_publisher(Clock, "/clock", LOOP_QOS)
        atk.matched(pub)
        atk.wait_for_time(2.0)
        pub.publish(M.clock_msg(M.to_ns(atk.odom[-1][1].header.stamp) + 1000 * 10 ** 9))

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    s = score_bag(bag)
    assert info["done"]
    gates_held(s)
    assert s["ise"] == pytest.approx(clean_ise(), rel=0.10)
    jumps = {n: s["rejected"].get(n, {}).get("/clock: a jump ahead of the last tick", 0)
             for n in ("/trajectory_node", "/controller_node", "/estimator_node")}
    # the controller's and estimator's clock is best effort, depth 1 (as rclpy's time
    # source): a real tick may overwrite the forged one before it is read
    assert jumps["/trajectory_node"] == 1 and max(jumps.values()) == 1, s["rejected"]


def test_huge_and_nan_values_anywhere_are_never_published_by_a_node(tmp_path):
    """1e308 and NaN on odom, cmd_wrench, reference and disturbance at the next stamp: every
    node refuses them, the run completes, and nothing the nodes publish is out of bounds."""
    injected = {}

    def attack(atk, procs):
        atk.wait_for_time(0.5)
        pubs = {"/odom": atk.node.create_publisher(Odometry, "odom", LOOP_QOS),
                "/cmd_wrench": atk.node.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS),
                "/disturbance": atk.node.create_publisher(AccelStamped, "disturbance", LOOP_QOS)}
        for pub in pubs.values():
            atk.matched(pub, by=("/recorder_node",))      # a spoof the recorder never heard is not in the bag
        atk.wait_for_time(1.0)
        for bad in (1e308, float("nan")):
            time.sleep(0.3)
            m = atk.odom[-1][1]
            ns = M.to_ns(m.header.stamp) + 10_000_000
            M.set_stamp(m.header.stamp, ns)
            m.pose.pose.position.x = bad
            pubs["/odom"].publish(m)
            pubs["/cmd_wrench"].publish(M.wrench_msg([bad, 0.0, bad, 0.0], ns))
            pubs["/disturbance"].publish(M.accel_msg([bad] * 6, ns))
            for t in pubs:
                injected[t] = injected.get(t, 0) + 1

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    s = score_bag(bag)
    assert info["done"]
    gates_held(s)
    assert s["ise"] == pytest.approx(clean_ise(), rel=0.10)
    data = read_bag(bag)
    for topic in ("/odom", "/cmd_wrench", "/disturbance", "/reference", "/ground_truth/cmd_wrench",
                  "/ground_truth/odom", "/ground_truth/disturbance"):
        bad = sum(1 for _, m in data[topic] if not all(math.isfinite(v) and abs(v) < 1e6 for v in all_values(m)))
        assert bad == injected.get(topic, 0), topic    # only the attacker's own messages


def test_a_rogue_second_command_publisher_is_ignored_and_warned(tmp_path):
    """A second node answering each odom at once with u1 = 0 (it wins every race)."""
    def attack(atk, procs):
        atk.wait_for_time(0.5)
        pub = atk.node.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
        atk.node.create_subscription(Odometry, "odom", lambda m: pub.publish(
            M.wrench_msg([0.0, 0.0, 0.0, 0.0], M.to_ns(m.header.stamp))), LOOP_QOS)

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    s = score_bag(bag)
    assert info["done"]
    gates_held(s)
    assert s["ise"] == pytest.approx(clean_ise(), rel=0.10)
    assert s["foreign_commands"] > 100
    assert "ignoring messages of a second publisher (/attacker)" in plant_log(bag)
    # ISCI comes from the commands the plant applied, not the rogue's zeros on the wire
    assert s["isci"] == pytest.approx(simulate(load_scenario("basic"), ControlOptions(), duration=DURATION).isci(),
                                      rel=1e-6)


def test_spoofed_odometry_at_the_next_stamp_is_ignored(tmp_path):
    """Five odom messages with the true pose + 0.5 m, stamped for the next sample."""
    def shift(m):
        m.pose.pose.position.x += 0.5

    def attack(atk, procs):
        spoof_next_odom(atk, shift, times=5, gap=0.05)

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    s = score_bag(bag)
    assert info["done"]
    gates_held(s)
    assert s["ise"] == pytest.approx(clean_ise(), rel=0.10)
    refused = sum(n for node in ("/estimator_node", "/controller_node")
                  for reason, n in s["rejected"].get(node, {}).items() if reason.startswith("odom: "))
    # each spoof refused by both nodes: a jump when it comes first, a stamp already taken
    # when the real one did, or ahead of the clock when the node is a sample behind
    assert refused == 2 * 5, s["rejected"]


def score_cli(bag) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", str(bag)], capture_output=True, text=True,
                          timeout=60)


def _forged_verdict(samples: int) -> DiagnosticArray:
    """A clean ending in plant_node's name, as the plant's last status says it, stamped
    after the real plant's last (the bag files a status at its stamp: the newest wins)."""
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    values = {"outcome": "completed", "outcome_kind": "flew", "samples": str(samples), "duration": "6.0",
              "period": "0.01", "deadline_misses": "0", "overruns": "0", "late_commands": "0"}
    msg = DiagnosticArray()
    M.set_stamp(msg.header.stamp, M.step_ns(samples + 100, 0.01))
    msg.status = [DiagnosticStatus(level=DiagnosticStatus.OK, name="/plant_node", message="links matched",
                                   values=[KeyValue(key=k, value=v) for k, v in values.items()])]
    return msg


def test_a_verdict_forged_in_a_gone_plants_name_is_refused_and_the_flight_scores_interrupted(tmp_path):
    """SIGTERM the plant at t = 3 s of a 6 s lockstep flight; once it has exited, a node
    *named* plant_node publishes five statuses "completed, flew, samples 300". The bag's
    verdict comes only from the publisher that flew: the recorder refuses the forgeries
    (counted in the bag), and the flight scores INCOMPLETE, interrupted, exit 1."""
    from rmfc_ros.stack.params import node_params, ros_args
    from rmfc_ros.stack.processes import node_executable, stop_processes
    bag = tmp_path / "bag"
    procs = {}
    atk = Attacker()
    try:
        for name, params in node_params(Flight(duration=DURATION, viz=False), bag):
            procs[name] = subprocess.Popen([node_executable(name), *ros_args(params)], stdout=subprocess.DEVNULL,
                                           stderr=subprocess.DEVNULL)
        atk.flight_over = lambda: procs["plant_node"].poll() is not None
        atk.wait_for_time(3.0)
        procs["plant_node"].send_signal(signal.SIGTERM)
        assert procs["plant_node"].wait(timeout=10) == 1
        impostor = rclpy.create_node("plant_node", context=atk.ctx)
        pub = impostor.create_publisher(DiagnosticArray, "diagnostics", LATCHED_MANY_QOS)
        end = time.monotonic() + 10
        while pub.get_subscription_count() < impostor.count_subscribers("diagnostics") or \
                pub.get_subscription_count() == 0:
            assert time.monotonic() < end, "the recorder never matched the impostor"
            time.sleep(0.01)
        for _ in range(5):
            pub.publish(_forged_verdict(300))
            time.sleep(0.1)
        time.sleep(0.5)
    finally:
        stop_processes(procs)
        atk.close()
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout, p.stdout + p.stderr
    assert "interrupted by SIGTERM at t=" in p.stdout, p.stdout
    assert "5 statuses in the name of /plant_node came from another publisher than its own" in p.stdout, p.stdout


def test_deny_odometry_drift_inside_every_gate_ends_the_run_naming_its_publisher(tmp_path):
    """For each real odom(k) a foreign odom(k+1) with the true attitude and velocity and a
    position offset growing 5 mm a sample: it passes every gate and, with the gates alone,
    wins every lockstep race and drives the vehicle off its reference. By default the
    plant ends the run as an infrastructure failure naming the publisher."""
    marker = 1.2345          # the attacker's own spoofs come back to it: not spoofed again

    def attack(atk, procs):
        atk.wait_for_time(1.0)
        pub = atk.node.create_publisher(Odometry, "odom", LOOP_QOS)
        n = [0]

        def spoof(m):
            if m.pose.covariance[35] == marker:
                return
            n[0] += 1
            M.set_stamp(m.header.stamp, M.to_ns(m.header.stamp) + 10_000_000)
            m.pose.pose.position.x += 0.005 * n[0]
            m.pose.covariance[35] = marker
            pub.publish(m)
        atk.node.create_subscription(Odometry, "odom", spoof, LOOP_QOS)

    info, bag = fly(tmp_path, attack)
    s = score_bag(bag)
    assert info["plant_rc"] == 1 and s["outcome"] == "failed", s
    assert s["outcome_kind"] == "infrastructure failure" and "/attacker also publishes /odom" in s["reason"], s
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout and "/attacker also publishes /odom" in p.stdout
    series = bag_series(bag)
    assert np.abs(series["position"] - series["reference"]).max() < 0.3      # the drift never took the vehicle


@pytest.mark.wallclock
def test_deny_a_second_command_publisher_in_realtime_flies_the_failsafe_and_fails_the_run(tmp_path):
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        pub = atk.node.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
        atk.node.create_subscription(Odometry, "odom", lambda m: pub.publish(
            M.wrench_msg([0.0, 0.0, 0.0, 0.0], M.to_ns(m.header.stamp))), LOOP_QOS)

    info, bag = fly(tmp_path, attack, mode="realtime", plant_params=RT_TOLERANT)
    s = score_bag(bag)
    assert info["plant_rc"] == 1 and s["outcome"] == "failed", s
    assert s["outcome_kind"] == "infrastructure failure", s
    assert "failsafe" in s["reason"] and "/attacker also publishes /cmd_wrench" in s["reason"], s
    assert "/attacker also publishes /cmd_wrench" in plant_log(bag)


def test_deny_a_second_reference_publisher_before_the_flight_keeps_it_on_the_ground(tmp_path):
    """A zombie trajectory from an earlier run (here: a publisher on reference that sends
    nothing): the flight does not start, and the plant says why."""
    def attack(atk, procs):
        pub = atk.node.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
        while "plant_node" not in procs or procs["plant_node"].poll() is None:
            time.sleep(0.05)
        del pub

    info, bag = fly(tmp_path, attack)
    assert info["plant_rc"] == 1 and not info["done"], info
    log = plant_log(bag)
    assert "2 publishers on /reference" in log and "/attacker" in log and "/trajectory_node" in log, log
    assert "Traceback" not in log


@pytest.mark.wallclock
@pytest.mark.parametrize("node, sig, when, times, mode", [
    ("plant_node", signal.SIGTERM, 1.0, 1, "lockstep"), ("plant_node", signal.SIGINT, 1.0, 2, "lockstep"),
    ("plant_node", signal.SIGTERM, None, 1, "lockstep"), ("controller_node", signal.SIGINT, 1.0, 1, "lockstep"),
    ("viz_node", signal.SIGINT, 1.0, 1, "lockstep"), ("recorder_node", signal.SIGTERM, 2.0, 1, "realtime")])
def test_a_signal_to_a_node_ends_it_promptly_with_its_outcome_and_no_traceback(tmp_path, node, sig, when, times,
                                                                               mode):
    """SIGTERM or SIGINT (once or twice; mid-flight, or before sample 0: when None) to one
    node. The plant's run then ends as an infrastructure failure that says so, with its
    outcome in the bag and its timing file; another node's exit is the plant's to judge
    (a peer gone: the run fails; realtime: after the failsafe, where a lost recorder used
    to leave a run that scored complete with a third of it recorded)."""
    marks = {}

    def attack(atk, procs):
        if when is None:      # constructed (a signal during its imports is Python's), held by start_settle
            while "plant_node" not in atk.node.get_node_names():
                time.sleep(0.01)
            time.sleep(0.2)
        else:
            atk.wait_for_time(when)
        p = procs[node]
        marks["t0"] = time.monotonic()
        for _ in range(times):
            p.send_signal(sig)
            time.sleep(0.05)
        p.wait(timeout=10)
        marks["exit_s"] = time.monotonic() - marks["t0"]

    info, bag = fly(tmp_path, attack, mode=mode, plant_params={"start_settle": 5.0} if when is None else
                    RT_TOLERANT if mode == "realtime" else None)
    log = (bag.parent / (bag.name + ".logs") / f"{node}.log").read_text()
    # within 1 s on a quiet machine (README); the bound is for a hang or a kill's escalation
    # (5 s), with room for a loaded machine, where a plant took 2.8 s
    assert marks["exit_s"] <= 3.0 and "Traceback" not in log, log
    name = signal.Signals(sig).name
    s = score_bag(bag) if when is not None else None
    if node == "plant_node":
        why = f"interrupted by {name} " + ("before the flight" if when is None else "at t=")
        assert info["plant_rc"] == 1 and why in info["error"] and info["outcome_kind"] == "infrastructure failure"
        if s is not None:
            assert s["outcome"] == "failed" and why in s["reason"], s
    elif node == "viz_node":        # not in the loop: the flight goes on
        assert info["plant_rc"] == 0 and s["complete"], s["problems"]
    else:
        assert info["plant_rc"] == 1 and info["outcome_kind"] == "infrastructure failure", info
        assert "gone" in info["error"], info


def forged_status(outcome: str = "completed"):
    """A DiagnosticArray saying /plant_node's run ended with `outcome`."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    values = [KeyValue(key="outcome", value=outcome), KeyValue(key="outcome_kind", value="flew")]
    return DiagnosticArray(status=[DiagnosticStatus(level=DiagnosticStatus.OK, name="/plant_node",
                                                    message="ok", values=values)])


def test_a_forged_plant_status_never_makes_a_run_complete(tmp_path):
    """Statuses saying "completed" named /plant_node from another node, from t = 1 s: the plant
    ends the run (a publisher on diagnostics it did not start with), and the bag, which
    names every publisher of each topic, is INCOMPLETE whatever status came last."""
    stop = threading.Event()

    def attack(atk, procs):
        atk.wait_for_time(1.0)
        pub = atk.node.create_publisher(DiagnosticArray, "diagnostics", HEALTH_QOS)
        while not stop.is_set() and procs["recorder_node"].poll() is None:
            pub.publish(forged_status())
            time.sleep(0.02)

    info, bag = fly(tmp_path, attack)
    stop.set()
    assert info["plant_rc"] == 1 and "/attacker also publishes /diagnostics" in info["error"], info
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout, p.stdout + p.stderr
    # the forgery named: by its publisher's name, or (a run the plant ended at once, the
    # recorder closed before the graph named the attacker) by the statuses it refused
    assert "/attacker published diagnostics with no status of its own" in p.stdout or \
        "in the name of /plant_node came from another publisher than its own" in p.stdout, p.stdout


@pytest.mark.parametrize("bad", ["1e308", "nan", "no points"])
def test_a_foreign_reference_that_cannot_be_scored_is_incomplete_not_corrupt_or_inf(tmp_path, bad):
    """One reference at the next stamp from a second publisher (gates: the run flies on):
    `rmfc score` used to give ISE = inf (1e308) or exit 2 "corrupt" (NaN, no points) for a
    flight that was fine. Now: INCOMPLETE, naming the second publisher, and a finite ISE."""
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        pub = atk.node.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
        atk.matched(pub)
        atk.wait_for_time(2.0)
        m = M.reference_msg(load_trajectory("square").sample(0.0), M.to_ns(atk.odom[-1][1].header.stamp) + 10**7)
        if bad == "no points":
            m.points = []
        else:
            m.points[0].transforms[0].translation.x = float(bad)
        pub.publish(m)
        time.sleep(0.5)

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    assert info["done"], info
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout and "/reference had 2 publishers at once" in p.stdout, \
        p.stdout + p.stderr
    assert "Traceback" not in p.stderr and "ISE=inf" not in p.stdout and "ISE=nan" not in p.stdout


def test_a_scaled_quaternion_on_odom_is_refused_by_every_node(tmp_path):
    """The true odometry of the next stamp with its quaternion scaled 1e6 (gates): every
    node used to normalise it silently; now each refuses it, and the flight flies on."""
    def scale(m):
        o = m.pose.pose.orientation
        o.x, o.y, o.z, o.w = o.x * 1e6, o.y * 1e6, o.z * 1e6, o.w * 1e6

    def attack(atk, procs):
        spoof_next_odom(atk, scale, times=1, gap=0.3)

    info, bag = fly(tmp_path, attack, plant_params=WARN)
    s = score_bag(bag)
    assert info["done"]
    gates_held(s)
    # each node refused it; at least one for its quaternion: the other may have taken the real
    # odometry of that stamp first (the first valid message of a stamp wins) and refused the
    # spoof as a stamp already taken
    why = {node: {r: n for r, n in s["rejected"].get(node, {}).items() if r.startswith("odom: ")}
           for node in ("/estimator_node", "/controller_node")}
    assert all(sum(w.values()) == 1 for w in why.values()), why
    assert any("odom: quaternion not of unit norm" in w for w in why.values()), why


@pytest.mark.wallclock
def test_realtime_commands_late_beyond_the_budget_make_the_bag_incomplete(tmp_path):
    """The controller stopped 30 ms of every 40 (SIGSTOP, SIGCONT) for 3 s of a realtime
    flight: its commands come after the next tick, but within command_timeout. The run
    used to score complete; beyond 5 % of the samples late it is INCOMPLETE, saying so."""
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        ctrl = procs["controller_node"]
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            ctrl.send_signal(signal.SIGSTOP)
            time.sleep(0.03)
            ctrl.send_signal(signal.SIGCONT)
            time.sleep(0.01)

    info, bag = fly(tmp_path, attack, mode="realtime", plant_params=RT_TOLERANT)
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout, p.stdout
    # a failsafe (a stall past command_timeout on a loaded machine) is INCOMPLETE too
    assert "commands came after the next tick (realtime budget 5%)" in p.stdout or "failsafe" in p.stdout, p.stdout
    if "failsafe" not in p.stdout:
        # the plant said so while it flew, at most once a second, and ended the run as the
        # machine's failure (never the law's result), saying what to do
        told = [line for line in (tmp_path / "bag.logs" / "plant_node.log").read_text().splitlines()
                if "periods late" in line]
        assert 1 <= len(told) <= len(range(int(RT_DURATION))) + 1, told
        assert "cmd_wrench from /controller_node came" in told[0] and "use realtime_priority or lockstep" in told[0]
        assert "this machine did not hold 100 Hz:" in info["error"] and "(budget 5%); use realtime_priority " \
            "or lockstep" in info["error"], info
        assert score_bag(bag)["outcome_kind"] == "infrastructure failure"


@pytest.mark.wallclock
def test_a_stopped_estimator_in_realtime_gives_a_failsafe(tmp_path):
    """SIGSTOP of the estimator for 3 s: no disturbance, no command, failsafe; the commands
    that come once it runs again are stale and never applied."""
    marks = {}

    def attack(atk, procs):
        atk.wait_for_time(2.0)
        procs["estimator_node"].send_signal(signal.SIGSTOP)
        marks["t"] = atk.sim_time()
        time.sleep(3.0)
        procs["estimator_node"].send_signal(signal.SIGCONT)

    info, bag = fly(tmp_path, attack, mode="realtime", duration=10.0)
    s = score_bag(bag)
    assert info["plant_rc"] == 1 and s["outcome"] == "failed" and "failsafe" in s["reason"]
    t_fs = float(s["failsafe_t"])
    assert marks["t"] <= t_fs <= marks["t"] + 0.2 + 0.05
    assert s["t_end"] <= t_fs + 0.5 + 0.02     # failsafe_duration, then the end
    truth = read_bag(bag, topics=["/ground_truth/odom"])["/ground_truth/odom"]
    assert max(math.hypot(*M.generalized_from_msg(m)[1][:3]) for _, m in truth
               if M.to_ns(m.header.stamp) * 1e-9 >= t_fs) < 2.0


@pytest.mark.parametrize("topic", ["cmd_wrench", "odom"])
def test_a_flood_of_10000_messages_never_gives_a_false_success(tmp_path, topic):
    """10,000 messages as fast as the attacker can publish (u1 = 0 commands, or copies of
    the last odometry moved 1 m) during a lockstep flight across processes."""
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        if topic == "cmd_wrench":
            pub = atk.node.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
            make = lambda: M.wrench_msg([0.0, 0.0, 0.0, 0.0], M.to_ns(atk.odom[-1][1].header.stamp))  # noqa: E731
        else:
            pub = atk.node.create_publisher(Odometry, "odom", LOOP_QOS)

            def make():
                m = atk.odom[-1][1]
                m.pose.pose.position.z += 1.0
                return m
        time.sleep(0.3)
        for _ in range(10_000):
            pub.publish(make())

    info, bag = fly(tmp_path, attack, duration=10.0, plant_params=WARN)
    s = score_bag(bag)
    # The flood overflows the topic's queue (depth 100) in the nodes that read it, so a real
    # message may be lost with it: then the loop waits, and after step_timeout the plant
    # names the new publisher on a loop topic, fails safe and ends the run as failed (the
    # stack's failure, not the law's). Never a false success.
    if info["done"]:
        gates_held(s)
        assert s["ise"] == pytest.approx(clean_ise(duration=10.0), rel=0.10)
    else:
        assert info["plant_rc"] == 1 and s["outcome"] == "failed" and "failsafe" in s["reason"]
        assert not s["complete"]
        p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", str(bag)], capture_output=True,
                           text=True, timeout=60)
        assert p.returncode == 1 and "INCOMPLETE" in p.stdout
    if topic == "cmd_wrench":
        assert s["foreign_commands"] > 1000


@pytest.mark.wallclock
def test_a_replayed_old_bag_on_cmd_wrench_is_ignored_in_realtime(tmp_path):
    old = tmp_path / "old"      # 6 s of old commands: the replay's discovery of the plant may take a while
    assert run_processes(Flight(controller="bs", duration=6.0), old)["done"]

    def attack(atk, procs):
        from rmfc_ros.ros.replay import Replayer
        atk.wait_for_time(1.0)
        # what `rmfc replay OLD --topics /cmd_wrench --rate 1` runs, from the attacker node,
        # which every node has long discovered: the old commands reach the live plant
        rep = Replayer(atk.node, old, ["/cmd_wrench"])
        end = time.monotonic() + 10
        while not rep.matched() and time.monotonic() < end:
            time.sleep(0.02)
        replay.append(rep.play(rate=1.0))

    replay = []
    info, bag = fly(tmp_path, attack, mode="realtime", duration=20.0, plant_params={**WARN, **RT_TOLERANT})
    assert replay[0] >= 600          # 6 s of commands and the replay's own /clock
    s = score_bag(bag)
    # on 2 cores the replay's work can starve the live controller past command_timeout:
    # then the failsafe ends the run, and the run says so, with the old commands seen so far
    if info["done"]:
        gates_held(s, also=("came after the next tick",))     # the starving, within command_timeout
        assert s["ise"] < 1e-3 and s["foreign_commands"] >= 600
    else:
        assert s["outcome"] == "failed" and "failsafe" in s["reason"] and not s["complete"]
        assert s["foreign_commands"] >= 1


def test_a_stopped_recorder_pauses_lockstep_and_loses_nothing(tmp_path):
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        procs["recorder_node"].send_signal(signal.SIGSTOP)
        time.sleep(1.0)
        procs["recorder_node"].send_signal(signal.SIGCONT)

    info, bag = fly(tmp_path, attack)
    s = score_bag(bag)
    assert info["done"] and s["complete"], s["problems"]
    n = int(round(DURATION / 0.01)) + 1
    counts = {t: len(v) for t, v in read_bag(bag).items()}
    for topic in ("/clock", "/odom", "/ground_truth/odom", "/reference", "/disturbance", "/cmd_wrench",
                  "/ground_truth/disturbance", "/ground_truth/cmd_wrench"):
        assert counts[topic] == n, topic


@pytest.mark.wallclock
def test_a_recorder_stalled_in_realtime_fails_the_record_and_says_what_is_missing(tmp_path):
    """A recorder that stops writing for 2 s of a realtime flight (SIGSTOP: from outside the
    process, what a disk that stalls its write() looks like): the flight flies on, as a
    vehicle in the air must, but the bag is not the whole flight, and neither the recorder
    nor `rmfc score` says otherwise (the rmw reports no keep-last overflow: 276 samples
    lost with lost_messages 0 and exit 0 before the recorder counted stamp gaps)."""
    def attack(atk, procs):
        atk.wait_for_time(1.0)
        procs["recorder_node"].send_signal(signal.SIGSTOP)
        time.sleep(2.0)
        procs["recorder_node"].send_signal(signal.SIGCONT)

    info, bag = fly(tmp_path, attack, mode="realtime", duration=6.0, plant_params=RT_TOLERANT)
    log = (bag.parent / (bag.name + ".logs") / "recorder_node.log").read_text()
    assert info["plant_rc"] == 0 and "the bag is not the whole flight" in log, log[-2000:]
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout and "samples missing" in p.stdout, p.stdout


def cpu_hogs(n=2):
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]


def test_a_stopped_controller_is_waited_for_and_the_bag_equals_the_quiet_flight(tmp_path):
    """Lockstep across processes, the controller SIGSTOPped for 5 s beside two CPU hogs:
    the plant waits (a warning naming the stopped peer), and every sample equals the
    quiet flight's (headless, which lockstep equals to 1e-9: test_stack)."""
    hogs = []

    def attack(atk, procs):
        atk.wait_for_time(1.0)
        hogs.extend(cpu_hogs())
        procs["controller_node"].send_signal(signal.SIGSTOP)
        time.sleep(5.0)
        procs["controller_node"].send_signal(signal.SIGCONT)

    try:
        info, bag = fly(tmp_path, attack)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    s = score_bag(bag)
    assert info["done"] and s["complete"], s["problems"]
    assert "stopped: /controller_node" in plant_log(bag)
    series = bag_series(bag)
    quiet = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"), duration=DURATION)
    assert len(series["cmd"]) == len(quiet.cmd) == round(DURATION / 0.01) + 1
    assert np.abs(series["cmd"] - quiet.cmd).max() < 1e-9
    assert s["ise"] == pytest.approx(quiet.ise(), rel=1e-9)


def test_a_killed_controller_ends_a_lockstep_run_failed_within_2_s_naming_it(tmp_path):
    marks = {}
    info, bag = fly(tmp_path, kill_controller_at(1.0, marks))
    assert info["plant_rc"] == 1 and marks["exit"] - marks["kill"] <= 2.0
    s = score_bag(bag)
    assert s["outcome"] == "failed" and not s["complete"]
    assert "/controller_node is gone: its process" in s["reason"], s["reason"]
    assert s["outcome_kind"] == "infrastructure failure"


@pytest.mark.wallclock     # the first plant must discover the second within its 3.5 s in the graph
def test_a_second_plant_is_refused_in_one_line_and_ends_the_first_run(tmp_path):
    procs_of_attack = {}

    def attack(atk, procs):
        atk.wait_for_time(1.0)
        from rmfc_ros.stack.processes import node_executable
        procs_of_attack["second"] = subprocess.run(
            [node_executable("plant_node"), "--ros-args", "-p", "wait_for_subscribers:=0"],
            capture_output=True, text=True, timeout=60)

    info, bag = fly(tmp_path, attack, duration=40.0)
    s = score_bag(bag)
    # deny by default: the flight the second plant joined ends too, as the stack's failure
    assert info["plant_rc"] == 1 and s["outcome_kind"] == "infrastructure failure", s
    # by name, or unnamed (a second plant that exits before the graph learns its name stays
    # unnamed), on whichever of its publishers the graph shows first: /clock, /odom, ...
    assert re.search(r"(/plant_node|a node not yet named in the graph) also publishes /\S+", s["reason"]), s
    second = procs_of_attack["second"]
    assert second.returncode == 1 and "Traceback" not in second.stderr
    # and the second ends failed in one line. Which line depends on discovery, which has no
    # bound: before its flight "/clock already has a publisher"; when its discovery was
    # slower than its start gate (two CPU hogs), at its first watch ("/plant_node also
    # publishes /odom") or, once the first flight has ended for its sake, for the peers it
    # started with ("/trajectory_node is gone")
    errors = [ln for ln in second.stderr.splitlines() if ln.startswith("PlantNode: error:")]
    assert len(errors) == 1, second.stderr


def set_parameter(atk, node, name, value):
    """One set_parameters call from the attacker; the SetParametersResult."""
    from rcl_interfaces.msg import Parameter as P
    from rcl_interfaces.msg import ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    cli = atk.node.create_client(SetParameters, f"/{node}/set_parameters")
    assert cli.wait_for_service(timeout_sec=10)
    kind = {float: ("PARAMETER_DOUBLE", "double_value"), bool: ("PARAMETER_BOOL", "bool_value"),
            str: ("PARAMETER_STRING", "string_value")}[type(value)]
    v = ParameterValue(type=getattr(ParameterType, kind[0]), **{kind[1]: value})
    fut = cli.call_async(SetParameters.Request(parameters=[P(name=name, value=v)]))
    end = time.monotonic() + 30
    while not fut.done() and time.monotonic() < end:
        time.sleep(0.01)
    return fut.result().results[0]


def test_parameters_act_from_the_next_sample_or_are_refused(tmp_path):
    answers = {}

    def attack(atk, procs):
        atk.wait_for_time(0.5)
        answers["filter"] = set_parameter(atk, "controller_node", "command_filter_wn", 30.0)
        answers["ff"] = set_parameter(atk, "controller_node", "feedforward", False)      # acts: commands change
        answers["ff_t"] = atk.sim_time()      # the newest sample when the answer came back
        atk.wait_for_time(3.0)
        answers["abort"] = set_parameter(atk, "plant_node", "abort_distance", 1.0)     # acts: the square is past 1 m
        answers["abort_t"] = atk.sim_time()

    info, bag = fly(tmp_path, attack, duration=20.0)
    assert not answers["filter"].successful and "fixed for the run" in answers["filter"].reason
    assert answers["ff"].successful and answers["abort"].successful
    s = score_bag(bag)
    # it acts from the next sample after the call, however long the call took in sim time
    # (a fast machine's lockstep flew 6 s during it)
    assert s["outcome"] == "failed" and "diverged" in s["reason"] and 3.0 <= s["t_end"] <= answers["abort_t"] + 0.02
    assert info["plant_rc"] == 1
    # the switch acts from the next sample: the commands leave the clean run's once the
    # answer is back (how far into the flight that is depends on the service call's wall
    # time against the lockstep's pace), and the vehicle then lags the square
    cmd = bag_series(bag)["cmd"]
    clean = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"), duration=s["t_end"]).cmd
    differs = np.flatnonzero(np.abs(cmd[:len(clean)] - clean[:len(cmd)]).max(axis=1) > 1e-9)
    assert differs.size and differs[0] * 0.01 <= answers["ff_t"] + 0.02


def test_a_huge_string_parameter_is_refused_and_never_gives_a_false_success(tmp_path):
    """64 MiB for a string parameter: refused by its length. rclpy turns the whole request
    into Python objects before any callback can refuse it (measured alone: 0.54 s for the
    call, one 209 ms stall of the node's executor): lockstep waits for it."""
    answers = {}

    def attack(atk, procs):
        atk.wait_for_time(0.5)
        answers["huge"] = set_parameter(atk, "controller_node", "gains_file", "x" * (64 << 20))

    info, bag = fly(tmp_path, attack, duration=10.0)
    assert not answers["huge"].successful and "longer than" in answers["huge"].reason
    s = score_bag(bag)
    assert info["done"] and s["complete"], s["problems"]
    assert s["ise"] == pytest.approx(clean_ise(duration=10.0), rel=1e-9)


@pytest.mark.parametrize("what", ["file", "readonly", "long"])
def test_a_bad_bag_path_is_one_line_before_the_flight(tmp_path, what):
    if what == "file":
        bag = tmp_path / "f"
        bag.write_text("x")
    elif what == "readonly":
        if os.geteuid() == 0:
            pytest.skip("root writes to read-only directories; the full-filesystem test covers root")
        d = tmp_path / "ro"
        d.mkdir(mode=0o500)
        bag = d / "b"
    else:
        bag = tmp_path / ("b" * 300)
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "run", "--bag", str(bag)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and "bag" in p.stderr


@pytest.fixture
def small_fs(tmp_path):
    d = tmp_path / "small"
    d.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(d)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here (needs root): {r.stderr.strip()}")
    yield d
    subprocess.run(["umount", "-l", str(d)])


def test_a_full_filesystem_is_one_line_and_the_bag_stays_readable(small_fs):
    bag = small_fs / "b"
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "run", "--bag", str(bag), "--controller", "bs"],
                       capture_output=True, text=True, timeout=180)
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert "bag write failed (No space left on device" in p.stderr
    assert "INCOMPLETE" in p.stderr
    s = score_bag(bag)                      # what was written reads back
    assert 0 < s["samples"] < 4001 and not s["complete"]


def _corrupt(src_bag, dst, how):
    import shutil
    shutil.copytree(src_bag, dst)
    f = next(dst.glob("*.mcap"))
    data = bytearray(f.read_bytes())
    if how == "bitflip":
        for i in range(len(data) // 3, len(data) // 3 + 4000, 97):
            data[i] ^= 0x10
    elif how == "magic":
        data[0:8] = b"notmcap!"
    f.write_bytes(bytes(data))
    return dst


@pytest.fixture(scope="module")
def short_bag(tmp_path_factory):
    bag = tmp_path_factory.mktemp("fault-bags") / "short"
    assert run_processes(Flight(controller="bs", duration=3.0), bag)["done"]
    return bag


@pytest.mark.parametrize("how", ["bitflip", "magic"])
def test_a_corrupted_bag_is_one_line_and_exit_2(short_bag, tmp_path, how):
    bag = _corrupt(short_bag, tmp_path / how, how)
    for cmd in ("score", "plot", "replay"):
        extra = ["--out", str(tmp_path / "plots")] if cmd == "plot" else []
        p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", cmd, str(bag), *extra],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 2, (cmd, p.stderr)
        assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_bitflips_anywhere_in_a_closed_bag_are_corrupt_never_a_cut_file(short_bag, tmp_path):
    """A record mangled mid-file (a chunk's length, an opcode) was read as the end of a
    cut file: exit 1 "cut short" for a damaged bag, depending on where the flips fell (9 of
    48 offsets). A file its writer closed ends with the MCAP magic: then it is corrupt."""
    import shutil
    raw = next(short_bag.glob("*.mcap")).read_bytes()
    kinds = []
    for k, start in enumerate(range(100, int(0.6 * len(raw)), len(raw) // 40)):
        bag = tmp_path / f"flip{k}"
        shutil.copytree(short_bag, bag)
        data = bytearray(raw)
        for i in range(start, min(len(data), start + 4000), 97):
            data[i] ^= 0x10
        next(bag.glob("*.mcap")).write_bytes(bytes(data))
        truncated = []
        try:
            read_bag(bag, truncated=truncated)
            kinds.append("cut" if truncated else "read")
        except ConfigError as e:
            kinds.append("corrupt" if "corrupt" in str(e) or "not a readable" in str(e) else str(e))
    assert set(kinds) <= {"corrupt", "read"} and kinds.count("corrupt") > len(kinds) // 2, kinds


def _copy(src, dst):
    import shutil
    shutil.copytree(src, dst)
    return dst, next(dst.glob("*.mcap"))


def _edit_metadata(bag, change) -> None:
    import yaml
    meta = bag / "metadata.yaml"
    data = yaml.safe_load(meta.read_text())
    change(data["rosbag2_bagfile_information"])
    meta.write_text(yaml.safe_dump(data, sort_keys=False))


def _topic_count(info, topic: str, n: int) -> None:
    for t in info["topics_with_message_count"]:
        if t["topic_metadata"]["name"] == topic:
            t["message_count"] = n


@pytest.mark.parametrize("lie, why", [
    (lambda i: i.update(message_count=i["message_count"] + 1), "metadata.yaml says {n1} messages, the bag holds {n}"),
    (lambda i: _topic_count(i, "/ground_truth/odom", 701),
     "metadata.yaml says 701 messages on /ground_truth/odom, the bag holds 301")])
def test_a_bag_whose_metadata_claims_more_than_it_holds_is_incomplete(short_bag, tmp_path, lie, why):
    """metadata.yaml claiming one message more than the MCAP holds, or 701 ground-truth
    samples against 301: each scored clean, exit 0. Now INCOMPLETE, saying which."""
    bag, _ = _copy(short_bag, tmp_path / "lie")
    import yaml
    n = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]["message_count"]
    _edit_metadata(bag, lie)
    p = score_cli(bag)
    assert p.returncode == 1 and "INCOMPLETE" in p.stdout, p.stdout
    assert why.format(n1=n + 1, n=n) in p.stdout, p.stdout
    assert "is not metadata.yaml's" in p.stdout           # the MCAP's own record still says the truth


@pytest.mark.parametrize("where", ["summary", "rosbag2 record"])
def test_a_bit_flipped_in_the_summary_or_the_rosbag2_record_is_corrupt(short_bag, tmp_path, where):
    """One bit flipped where no chunk CRC reaches: in the MCAP summary (its statistics),
    or in the rosbag2 metadata record (outside every chunk): both scored clean, exit 0.
    The summary's CRC and the data section's CRC find them: corrupt, one line, exit 2."""
    from mcap.stream_reader import StreamReader
    bag, f = _copy(short_bag, tmp_path / "flip")
    data = bytearray(f.read_bytes())
    if where == "summary":
        footer = [r for r in StreamReader(open(f, "rb")).records][-1]
        i = footer.summary_start + (footer.summary_offset_start - footer.summary_start) // 2
    else:
        i = data.index(b"rosbag2_bagfile_information" if b"rosbag2_bagfile_information" in data else b"message_count")
    data[i] ^= 0x01
    f.write_bytes(bytes(data))
    p = score_cli(bag)
    assert p.returncode == 2 and "corrupt" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "crc" in p.stderr.lower(), p.stderr


def test_a_bag_cut_at_its_end_keeps_every_chunk(short_bag, tmp_path):
    import shutil
    bag = tmp_path / "cut"
    shutil.copytree(short_bag, bag)
    f = next(bag.glob("*.mcap"))
    f.write_bytes(f.read_bytes()[:-100])
    whole, cut = score_bag(short_bag), score_bag(bag)
    assert cut["samples"] == whole["samples"] and cut["ise"] == whole["ise"]
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", str(bag)], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0, p.stdout    # the data section is whole: nothing is missing


def test_a_stray_mcap_beside_the_bag_is_not_merged(short_bag, tmp_path):
    import shutil
    bag = tmp_path / "stray"
    shutil.copytree(short_bag, bag)
    shutil.copy(next(bag.glob("*.mcap")), bag / "zz_stray.mcap")
    assert score_bag(bag)["samples"] == score_bag(short_bag)["samples"]
    assert score_bag(bag)["duplicate_stamps"] == {}


def test_a_nan_command_in_a_bag_is_one_line(short_bag, tmp_path):
    """A bag whose applied commands hold a NaN (written with our writer): INCOMPLETE."""
    from rclpy.serialization import deserialize_message, serialize_message

    from rmfc_ros.bag.mcap_io import BagWriter, bag_messages, message_class, qos_yaml
    raw = bag_messages(short_bag)
    out = tmp_path / "nan"
    w = BagWriter(out, {t: (name, qos_yaml(True)) for _, t, name, _ in raw})
    seen = 0
    for log, t, name, data in raw:
        if t == "/ground_truth/cmd_wrench":
            seen += 1
            if seen == 51:
                m = deserialize_message(data, message_class(name))
                m.wrench.force.z = float("nan")
                data = serialize_message(m)
        w.write(t, data, log)
    w.close()
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "score", str(out)], capture_output=True, text=True,
                       timeout=60)
    # the sample cannot be scored: left out and said, never a NaN score or "corrupt"
    assert p.returncode == 1 and "Traceback" not in p.stderr and "1 samples could not be scored" in p.stdout
    assert "ISE=nan" not in p.stdout


def _rmfc_run(tmp_path, *flags) -> tuple[subprocess.Popen, "Attacker"]:
    """`rmfc run` flying a flight (lockstep unless flags say), and an attacker on its domain
    that hears it fly."""
    atk = Attacker()
    tmp_path.mkdir(parents=True, exist_ok=True)
    p = subprocess.Popen([sys.executable, "-m", "rmfc_ros.cli", "run", "--duration", str(RT_DURATION), "--no-viz",
                          "--bag", str(tmp_path / "bag"), *flags], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    atk.flight_over = lambda: p.poll() is not None
    return p, atk


def _gone(pids, within: float) -> list[int]:
    """The pids still running (not a zombie) `within` s from now, waited for up to then."""
    import psutil
    end = time.monotonic() + within
    while True:
        alive = [pid for pid in pids if psutil.pid_exists(pid) and psutil.Process(pid).status() != psutil.STATUS_ZOMBIE]
        if not alive or time.monotonic() > end:
            return alive
        time.sleep(0.05)


@pytest.mark.parametrize("processes", [True, False], ids=["processes", "one-process"])
def test_sigterm_to_rmfc_run_ends_every_node_closes_the_bag_and_exits_143(tmp_path, processes):
    """What `timeout` or a CI runner sends: one line, exit 143, no node process left (the
    orphans of a killed run made every later flight on the domain fail), and the bag
    closed, scoring INCOMPLETE as interrupted. Before: exit -15 at once, all six nodes
    still running 15 s later, the bag open."""
    import psutil
    # 20 s: a 6 s lockstep flight in one process was over in 1.7 s of wall time, at times
    # before the attacker had matched the plant's odom and heard any sample of it
    p, atk = _rmfc_run(tmp_path, *(["--processes"] if processes else []), "--duration", "20")
    try:
        atk.wait_for_time(2.0)
        children = [c.pid for c in psutil.Process(p.pid).children(recursive=True)]
        p.send_signal(signal.SIGTERM)
        out, err = p.communicate(timeout=30)
    finally:
        atk.close()
        if p.poll() is None:
            p.kill()
    assert p.returncode == 143 and err.strip().splitlines()[-1] == "rmfc: terminated (SIGTERM)", err
    assert "Traceback" not in out + err, err
    assert len(children) == (5 if processes else 0) and _gone(children, within=1.0) == []
    s = score_cli(tmp_path / "bag")
    assert s.returncode == 1 and "INCOMPLETE" in s.stdout and "interrupted by SIGTERM at t=" in s.stdout, s.stdout


def test_the_nodes_of_a_killed_rmfc_end_with_it(tmp_path):
    """kill -9 of `rmfc run --processes` (no handler can run): each node has the kernel's
    SIGTERM for its parent's death (PR_SET_PDEATHSIG) and ends, its bag closed."""
    import psutil
    # 60 s, killed at t = 2 s: the attacker is not waited for, and a 6 s flight was over
    # (1.5 s of wall time) before its discovery had heard one odom
    p, atk = _rmfc_run(tmp_path, "--processes", "--duration", "60")
    try:
        atk.wait_for_time(2.0)
        children = [c.pid for c in psutil.Process(p.pid).children(recursive=True)]
        p.kill()
        p.communicate(timeout=30)
    finally:
        atk.close()
    assert len(children) == 5 and _gone(children, within=SHUTDOWN_WAIT) == []
    assert score_bag(tmp_path / "bag")["t_end"] >= 1.5       # closed: readable up to about the kill


SHUTDOWN_WAIT = 5.0   # [s] a node's bounded ending (lifetime.TEARDOWN_TIMEOUT) with margin for a loaded machine


@pytest.mark.parametrize("mode", ["lockstep", pytest.param("realtime", marks=pytest.mark.wallclock)])
def test_a_second_rmfc_run_on_the_same_domain_ends_at_once_naming_the_other_stack(tmp_path, mode):
    """A second in-process `rmfc run` on the same domain and namespace, started at the
    first one's t = 2 s: it took the first stack's controller as its command source and
    waited for its sample 0 for 144 s (2 of 5 tries, under load). Now the first ends, exit 1
    in one line, naming the second's publisher or clock; the second either refuses in one
    line naming the first or, once the first has gone, flies alone; never a hang. (Whether
    the second meets the first depends on discovery: test_supervisor pins the case it was.)"""
    flags = ["--mode", mode, *(["--realtime-priority", "20"] if mode == "realtime" else [])]
    # 60 s: a lockstep flight flies 4-5x faster than real time, and the second takes seconds to start
    first, atk = _rmfc_run(tmp_path / "a", *flags, "--duration", "60")
    second = None
    try:
        atk.wait_for_time(2.0)
        second = subprocess.Popen([sys.executable, "-m", "rmfc_ros.cli", "run", "--duration", "20", "--no-viz",
                                   "--bag", str(tmp_path / "b" / "bag"), *flags], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONFAULTHANDLER": "1"})
        try:
            out2, err2 = second.communicate(timeout=60)
        except subprocess.TimeoutExpired:           # say where it hung: its lines, and every thread's stack
            second.send_signal(signal.SIGABRT)      # PYTHONFAULTHANDLER: the stacks on stderr
            out2, err2 = second.communicate()
            pytest.fail(f"the second rmfc run did not end within 60 s:\n{out2[-2000:]}\n{err2[-4000:]}")
        out1, err1 = first.communicate(timeout=60)
    finally:
        atk.close()
        for p in (first, second):
            if p is not None and p.poll() is None:
                p.kill()
    other = ("also publishes", "already has a publisher", "publishers on", "2 publishers")
    assert first.returncode == 1 and any(w in err1 for w in other), err1
    assert second.returncode in (0, 1) and "Traceback" not in err1 + err2, err2
    if second.returncode == 1:
        assert err2.strip().splitlines()[-1].startswith("rmfc: error: "), err2


def test_a_plant_whose_peer_took_another_plants_clock_refuses_before_its_flight():
    """A second stack started while another flew: its nodes took the first plant's /clock
    (t = 4.2 s), its own plant's ticks from 0 were then older than their last and refused,
    and the flight hung at its second sample ("waiting for cmd_wrench at t=0.01 s; every
    peer is running", 60 s). A plant's first tick is its flight's, so a peer that reports
    one before it is a refusal in one line."""
    from types import SimpleNamespace

    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

    from rmfc_ros.ros.health import READY
    from rmfc_ros.ros.sim_clock import FIRST_TICK
    from sim_node.start_gate import StartGate
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("plant_node", context=ctx)
        node.out = SimpleNamespace(odom_pub=node.create_publisher(Odometry, "odom", LOOP_QOS))
        cfg = SimpleNamespace(wait_for_nodes="", start_timeout=30.0, start_settle=0.0, wait_for_subscribers=0,
                              wait_for_recorder=False, foreign_publishers="stop")
        failed = []
        gate = StartGate(node, cfg, [], False, failed.append)

        def status(**values):
            return DiagnosticArray(status=[DiagnosticStatus(name="/controller_node", message=READY, values=[
                KeyValue(key=k, value=v) for k, v in values.items()])])
        gate.on_status(status())
        assert not gate.heard_another_clock() and failed == []     # a peer that took no tick
        gate.on_status(status(**{FIRST_TICK: "4.210"}))
        assert gate.heard_another_clock() and failed == [
            "/controller_node took a /clock tick at t=4.210 s before this plant's flight: another plant's clock "
            "(one plant per namespace and one clock)"]
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
