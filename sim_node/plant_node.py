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
"""plant_node: the simulator on ROS, and the vehicle's flight controller (DESIGN.md 1, 4, 5, 8).

pub: /clock, odom (measured), ground_truth/odom, ground_truth/disturbance,
ground_truth/cmd_wrench (the command applied to each sample), diagnostics;
sub: cmd_wrench (from one publisher, source_lock.py), recorder/progress, diagnostics.

lockstep: publish sample k, wait for the cmd_wrench stamped t_k, integrate to t_{k+1}.
  A command is valid only for the sample it is stamped for; none within step_timeout
  (wall) means the controller is lost: failsafe. With wait_for_recorder, sample k goes
  out only once the recorder holds sample k - RECORD_WINDOW, so a stopped recorder
  pauses the flight instead of losing messages (the window stays below the topics'
  queue depth).
realtime: a 100 Hz wall timer steps with the newest valid command (ZOH), from the first
  command on (sample 0 waits for it, step_timeout at most); a command is valid for
  command_timeout (sim time) after its stamp, then failsafe. A period over 1.5x nominal
  is an overrun (logged, counted).
A fleet (fleet.launch.py) has one clock: its leader plant (`fleet`: the followers'
  namespaces) publishes /clock and sends sample k+1 only once every follower has applied
  sample k (their ground_truth/cmd_wrench); a follower (`clock: follow`) publishes its
  sample k when tick k arrives. Lockstep only. The leader's end is the fleet's: a
  follower whose clock is gone ends failed.
Failsafe (safety.failsafe_command): level, brake, descend for failsafe_duration, then the
run ends as failed ("failsafe at t = ..."), in the diagnostics (so in the bag) and in
the exit status. Both modes start once every link is matched (try_start).
"""
from __future__ import annotations

import json
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from rmfc_ros.ros import messages as M
from rmfc_ros.ros.health import (READY, Health, endpoint_name, full_name, reported_endpoints, statuses,
                                 topology_waiting)
from rmfc_ros.ros.node_common import (CLOCK_QOS, HEALTH_QOS, LOOP_QOS, PROGRESS_TOPIC, clock_subscription, declare,
                                      frames_from_params, limits_from_params, live_parameters, run_node)
from rmfc_ros.core.rotations import body_rates_to_euler_rates
from rmfc_ros.ros.inputs import wrench_input
from rmfc_ros.core.safety import FailsafeParams, failsafe_command, saturate_command
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.ros.source_lock import SingleSource
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, load_trajectory
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, load_vehicle
from sim_node.simulator import Simulator

# Samples the plant may run ahead of the recorder (lockstep): below LOOP_QOS's depth of
# 100, so a reliable writer never overwrites a sample the recorder has not taken.
RECORD_WINDOW = 50
# Wall seconds a plant listens to the graph before its flight may start (two plants on
# one domain: the second must see the first; localhost discovery takes ~0.1 s).
DISCOVERY_S = 1.0
CLOSE_WAIT = 0.15


class PlantNode(Node):
    def __init__(self, **kw):
        super().__init__("plant_node", **kw)
        scenario = declare(self, "scenario", "basic", "scenario name or YAML path")
        vehicle = declare(self, "vehicle", DEFAULT_VEHICLE, "vehicle name or YAML path (config/vehicles)")
        trajectory = declare(self, "trajectory", DEFAULT_TRAJECTORY, "the flight's trajectory (its "
                             "duration is the flight's unless `duration` is set)")
        self.mode = declare(self, "mode", "lockstep", "time mode", choices=("lockstep", "realtime"))
        self.duration = declare(self, "duration", 0.0, "flight time [s]; 0 = the trajectory's", 0.0, 3600.0)
        Ts = declare(self, "period", 0.01, "control period [s]", 0.001, 0.1)
        self.timeout = declare(self, "step_timeout", 2.0, "lockstep: wall seconds to wait for a "
                               "sample's command before the controller counts as lost", 0.001, 60.0)
        # 0.2 s: a held wrench holds its torques too, so the tilt error grows with the square
        # of the hold (measured: held 0.5 s from t = 2 s of the square the vehicle reached
        # 2.2 m/s; 0.2 s stays below 1 m/s). PX4's 1 s (COM_OF_LOSS_T) is for setpoints.
        self.command_timeout = declare(self, "command_timeout", 0.2, "realtime: sim seconds a "
                                       "command stays valid after its stamp", 0.001, 10.0)
        self.failsafe_duration = declare(self, "failsafe_duration", 0.5, "sim seconds flown on the "
                                         "failsafe before the run ends", 0.0, 600.0)
        seed = declare(self, "noise_seed", -1, "noise seed, -1 = the scenario's", -1, 2 ** 31 - 1)
        self.min_subs = declare(self, "wait_for_subscribers", 1, "odom subscribers to wait for", 0, 100)
        names = declare(self, "wait_for_nodes", "", "comma-separated nodes (relative to this namespace) "
                        "whose diagnostics must say their links are matched before the flight")
        ns = self.get_namespace().rstrip("/")
        self.wait_for_nodes = [n if n.startswith("/") else f"{ns}/{n}" for n in map(str.strip, names.split(",")) if n]
        self.clock_role = declare(self, "clock", "publish", "publish: this plant's /clock; follow: step on "
                                  "the fleet leader's (lockstep)", choices=("publish", "follow"))
        fleet = declare(self, "fleet", "", "leader of a fleet: comma-separated namespaces of the follower "
                        "plants to keep in step (e.g. /uav2,/uav3)")
        self.followers = [("/" + f.strip().strip("/")) for f in fleet.split(",") if f.strip()]
        if (self.followers or self.clock_role == "follow") and self.mode != "lockstep":
            raise ValueError("a fleet (clock:=follow or fleet:=...) flies in mode lockstep")
        if self.followers and self.clock_role == "follow":
            raise ValueError("a follower (clock:=follow) cannot lead a fleet (fleet:=...)")
        self.wait_for_recorder = declare(self, "wait_for_recorder", False, "lockstep: pause for the "
                                         "recorder (recorder/progress), and start only once it is up")
        self.start_timeout = declare(self, "start_timeout", 30.0, "wall time to wait for them [s]", 0.1, 3600.0)
        self.abort_distance = declare(self, "abort_distance", 100.0, "distance from the origin that "
                                      "ends the run as diverged [m]", 1.0, 1e6)
        self.settle = declare(self, "start_settle", 0.5, "wait after every link is matched [s]", 0.0, 60.0)
        self.timing_file = declare(self, "timing_file", "", "JSON file to write the wall times of "
                                   "samples and command latencies to at exit; empty = none")
        self.limits, setters = limits_from_params(self)
        self.frames = frames_from_params(self)
        setters.update({
            "step_timeout": lambda v: setattr(self, "timeout", v),
            "command_timeout": lambda v: setattr(self, "command_timeout", v),
            "failsafe_duration": lambda v: setattr(self, "failsafe_duration", v),
            "abort_distance": lambda v: setattr(self, "abort_distance", v)})
        live_parameters(self, setters)
        try:
            sc = load_scenario(scenario)
            body = load_vehicle(vehicle)
            if not self.duration:
                self.duration = load_trajectory(trajectory).duration
        except ConfigError as e:
            raise ValueError(str(e)) from None
        if seed >= 0:
            sc = sc.with_seed(seed)
        self.sim = Simulator(sc, body, Ts)
        self.failsafe_params = FailsafeParams()
        self.n_steps = int(round(self.duration / Ts))
        self.Ts = Ts
        self.deadline_misses = 0
        self.overruns = 0
        self.done = False
        self.failed = None
        self.started = False
        self.failsafe_at = None        # sim time [s] the failsafe engaged
        self.failsafe_reason = None
        self._created = time.monotonic()
        self.cmd = self.sim.last_cmd.copy()
        self.cmd_ns = None             # stamp of self.cmd (realtime), None before the first
        self.recorded_ns = -1          # newest sample the recorder holds
        self._blocked = False          # lockstep: the next sample waits (recorder, fleet, tick)
        self._blocked_at = None        # wall time [s] it began waiting
        self.tick_ns = -1              # follower: the newest tick of the leader's clock
        self.fleet_ns = {}             # leader: follower namespace -> newest sample it applied
        self.fleet_done = set()        # leader: followers whose run has ended
        self._last_tick = None
        self._last_overrun_log = 0.0
        self.health = Health(self, stamp=lambda: self.ns())
        # realtime: best effort, as rclcpp's ClockQoS and `ros2 bag play --clock` publish it
        # (a late tick is superseded by the next); lockstep: every tick is a sample
        self.clock_pub = None if self.clock_role == "follow" else \
            self.create_publisher(Clock, "/clock", CLOCK_QOS if self.mode == "realtime" else LOOP_QOS)
        self.odom_pub = self.create_publisher(Odometry, "odom", LOOP_QOS)
        self.truth_pub = self.create_publisher(Odometry, "ground_truth/odom", LOOP_QOS)
        self.dist_pub = self.create_publisher(AccelStamped, "ground_truth/disturbance", LOOP_QOS)
        self.applied_pub = self.create_publisher(WrenchStamped, "ground_truth/cmd_wrench", LOOP_QOS)
        # one message per topic, refilled every period (messages.py)
        self._msgs = {"clock": Clock(), "truth": Odometry(), "odom": Odometry(), "dist": AccelStamped(),
                      "applied": WrenchStamped()}
        self.cmd_source = SingleSource(self, WrenchStamped, "cmd_wrench", LOOP_QOS, self.on_cmd)
        self.health.watch(self.cmd_source)
        self.create_subscription(Clock, PROGRESS_TOPIC, self.on_progress, LOOP_QOS)
        self.peers = {}                # node name -> (level, message, values) from diagnostics
        self.plants_started = set()    # wall time [s] each plant heard of started its flight
        self.started_at = None
        self.create_subscription(DiagnosticArray, "diagnostics", self.on_diagnostics, HEALTH_QOS)
        if self.clock_role == "follow":
            clock_subscription(self, self.on_clock)
        for f in self.followers:
            self.create_subscription(WrenchStamped, f"{f}/ground_truth/cmd_wrench",
                                     (lambda name: lambda m: self.on_follower_applied(name, m))(f), LOOP_QOS)
            self.create_subscription(DiagnosticArray, f"{f}/diagnostics", self.on_follower_status, HEALTH_QOS)
        self._ready_at = None
        self._held = []            # (publisher, message) of the ground truth, see publish_sample
        self.publish_times = []    # wall time [s, monotonic] of each sample's odom
        self.latencies = []        # realtime: odom publish -> its cmd_wrench received [s]
        self.late_commands = 0     # realtime: commands that came after the next tick
        self._warned_publishers = set()
        if self.mode == "lockstep":
            # start-up checks and the deadline watchdog; a timer firing every few steps
            # costs the loop an executor pass, so a quarter of the timeout, at most 0.1 s
            self.create_timer(max(0.001, min(0.1, self.timeout / 4)), self.on_watchdog)
        else:
            self.create_timer(Ts, self.on_tick)

    # ---- records -------------------------------------------------------------------
    def stepping_time(self) -> float:
        """Wall seconds from the first sample to the last (start-up excluded)."""
        return self.publish_times[-1] - self.publish_times[0] if self.publish_times else 0.0

    def timing(self) -> dict:
        """The run summary: steps, outcome, failsafe, deadline misses, overruns, refused and
        foreign commands, the monotonic time [s] of each sample's odom and, in realtime,
        each odom -> cmd_wrench latency [s] and how many commands came after the next tick."""
        return {"steps": self.sim.k, "stepping_s": self.stepping_time(), "deadline_misses": self.deadline_misses,
                "failed": self.failed, "failsafe_t": self.failsafe_at, "overruns": self.overruns,
                "rejected": dict(self.health.counts), "foreign_commands": self.cmd_source.foreign,
                "publish_times": self.publish_times, "latencies": self.latencies,
                "late_commands": self.late_commands, "duration": self.duration}

    def close(self) -> None:
        """Flush the last status and ground truth to their readers (CLOSE_WAIT s in all, so a
        failed run still exits at once: a reader that died never acknowledges), write the
        timing file."""
        end = time.monotonic() + CLOSE_WAIT
        for pub in (self.health.pub, self.applied_pub, self.truth_pub, self.dist_pub):
            left = end - time.monotonic()
            if left <= 0 or not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
                break
        self.cmd_source.destroy()
        if self.timing_file:
            with open(self.timing_file, "w") as f:
                json.dump(self.timing(), f)

    def ns(self) -> int:
        return M.step_ns(self.sim.k, self.Ts)

    # ---- the loop ------------------------------------------------------------------
    def publish_sample(self) -> None:
        """/clock and odom of sample k now; its ground truth once the command is in.

        On one executor every message published before the estimator's disturbance waits
        its turn in the odom -> cmd_wrench window, and the ground truth is only recorded:
        held, it goes out when the command arrives (measured, realtime, one process: two
        recorder callbacks fewer in the window). It is the same data with the same stamps.
        """
        odom, truth = self.sim.measure()
        ns = self.ns()
        if self.clock_pub is not None:
            self.clock_pub.publish(M.clock_msg(ns, out=self._msgs["clock"]))
        truth_msg = M.odom_msg(truth, ns, out=self._msgs["truth"], frames=self.frames)
        # without sensor noise the measured odometry is the true one: one message for both
        self.odom_pub.publish(truth_msg if odom is truth else
                              M.odom_msg(odom, ns, out=self._msgs["odom"], frames=self.frames))
        self.publish_times.append(time.monotonic())
        self._held.append((self.truth_pub, truth_msg))

    def release(self) -> None:
        """Publish the held ground truth (before its messages are refilled)."""
        for pub, msg in self._held:
            pub.publish(msg)
        self._held.clear()

    def record_window_open(self) -> bool:
        """Lockstep with a recorder: may sample k go out (the recorder holds k - RECORD_WINDOW)?"""
        if not (self.wait_for_recorder and self.mode == "lockstep"):
            return True
        return self.recorded_ns >= M.step_ns(self.sim.k - RECORD_WINDOW, self.Ts)

    def fleet_in_step(self) -> bool:
        """Leader: has every follower still flying applied sample k - 1?"""
        prev = M.step_ns(self.sim.k - 1, self.Ts)
        return all(self.fleet_ns.get(f, -1) >= prev for f in self.followers if f not in self.fleet_done)

    def may_publish(self) -> str | None:
        """Why sample k cannot go out yet (the recorder, the fleet, the leader's tick), or None."""
        if not self.record_window_open():
            return "the recorder"
        if self.followers and not self.fleet_in_step():
            return "the fleet"
        if self.clock_role == "follow" and self.tick_ns < self.ns():
            return "the clock"
        return None

    def resume(self) -> None:
        """Send the sample that was waiting, once nothing holds it back."""
        if self._blocked and not self.done and self.may_publish() is None:
            self._blocked = False
            if self.failsafe_at is None:
                self.publish_sample()
            else:
                self.fly_failsafe()

    def advance(self, cmd) -> None:
        """Apply cmd to sample k: record it, integrate to k+1, publish sample k+1."""
        self.release()
        ns = self.ns()
        dist = M.accel_msg(self.sim.true_disturbance(cmd), ns, frame=self.frames.odom, out=self._msgs["dist"])
        self._held.append((self.dist_pub, dist))
        self.applied_pub.publish(M.wrench_msg(cmd, ns, out=self._msgs["applied"], frame=self.frames.base))
        if self.sim.k >= self.n_steps:
            self.finish()
            return
        self.sim.step(cmd)
        x = self.sim.plant.state
        if not (np.isfinite(x).all() and np.linalg.norm(x[0:3]) < self.abort_distance):
            self.fail(f"the vehicle diverged at t={self.sim.t:.2f} s")
            return
        if self.failsafe_at is not None and self.sim.t - self.failsafe_at >= self.failsafe_duration - 1e-9:
            self.fail(f"failsafe at t = {self.failsafe_at:.2f} s: {self.failsafe_reason}")
            return
        if self.may_publish() is None:
            self.publish_sample()
        else:
            self._blocked, self._blocked_at = True, time.monotonic()

    def summarize(self, outcome: str) -> None:
        """The run's outcome and counters into the last diagnostics status (so the bag)."""
        h = self.health
        for key, value in (("outcome", outcome), ("samples", self.sim.k + 1), ("duration", self.duration),
                           ("period", self.Ts), ("deadline_misses", self.deadline_misses),
                           ("overruns", self.overruns), ("late_commands", self.late_commands),
                           ("foreign_commands", self.cmd_source.foreign),
                           ("unattributed_commands", self.cmd_source.unattributed)):
            h.set(key, value)
        h.publish(force=True)

    def finish(self) -> None:
        self.release()
        self.done = True
        self.summarize("completed")
        self.get_logger().info(f"{self.sim.k} steps in {self.stepping_time():.3f} s wall "
                               f"({self.deadline_misses} deadline misses, {self.overruns} overruns)")

    def fail(self, why: str) -> None:
        """End the run as failed: logged, in diagnostics, in `failed` (the exit status 1)."""
        self.failed = why
        self.get_logger().error(why)
        self.release()
        self.done = True
        self.health.level = DiagnosticStatus.ERROR
        self.health.message = why
        self.health.set("reason", why)
        self.summarize("failed")

    def engage_failsafe(self, reason: str) -> None:
        self.failsafe_at, self.failsafe_reason = self.sim.t, reason
        self.health.count("failsafe")
        self.health.set("failsafe_t", f"{self.failsafe_at:.2f}")
        self.get_logger().warn(f"FAILSAFE at t = {self.sim.t:.2f} s: {reason}; levelling and descending "
                               f"for {self.failsafe_duration} s, then the run ends as failed")

    def failsafe_cmd(self) -> np.ndarray:
        x = self.sim.plant.state
        eta = x[6:9]
        q = np.concatenate((x[0:3], eta))
        q_dot = np.concatenate((x[3:6], body_rates_to_euler_rates(eta, x[9:12])))
        p = self.sim.plant.p
        # the flight controller's own hover-thrust estimate: here the true flying mass
        cmd = failsafe_command(q, q_dot, self.sim.plant.mass, (p.Ix, p.Iy, p.Iz), p.g, self.failsafe_params)
        return saturate_command(cmd, self.limits)

    # ---- inputs ----------------------------------------------------------------------
    def on_cmd(self, msg: WrenchStamped) -> bool:
        """A cmd_wrench from the source (SingleSource); True if it was taken."""
        if self.done:
            return False
        got = wrench_input(msg, self.limits, self.frames)
        if isinstance(got, str):
            return self.health.refuse("cmd_wrench", got)
        ns, cmd = got
        if not self.started:
            return self.health.refuse("cmd_wrench", "before the flight")
        if self.mode == "realtime":
            if ns > self.ns():
                return self.health.refuse("cmd_wrench", "stamp ahead of the clock")
            if self.cmd_ns is not None and ns <= self.cmd_ns:
                return self.health.refuse("cmd_wrench", "stamp not newer than the last accepted")
            # every command is charged to the sample it answers, a late one too (it is
            # still applied, from the next tick on), so the percentiles cover them all
            k = ns // M.step_ns(1, self.Ts)
            if 0 <= k < len(self.publish_times):
                self.latencies.append(time.monotonic() - self.publish_times[k])
                self.late_commands += k < self.sim.k
            self.cmd, self.cmd_ns = cmd, ns
            self.release()
            return True
        if ns != self.ns() or self._blocked or self.failsafe_at is not None:
            return self.health.refuse("cmd_wrench", "not for the current sample")
        self.cmd, self.cmd_ns = cmd, ns
        self.advance(cmd)
        return True

    def on_progress(self, msg: Clock) -> None:
        self.recorded_ns = max(self.recorded_ns, M.to_ns(msg.clock))
        self.resume()

    def on_clock(self, msg: Clock) -> None:
        """Follower: the leader's tick k lets this plant's sample k out."""
        self.tick_ns = max(self.tick_ns, M.to_ns(msg.clock))
        if self.started:
            self.resume()

    def on_follower_applied(self, follower: str, msg: WrenchStamped) -> None:
        self.fleet_ns[follower] = max(self.fleet_ns.get(follower, -1), M.to_ns(msg.header.stamp))
        self.resume()

    def on_follower_status(self, msg: DiagnosticArray) -> None:
        """Leader: a follower's readiness ("armed") and its end (an outcome)."""
        got = statuses(msg)
        self.peers.update(got)
        for name, (_, _, values) in got.items():
            if "outcome" in values:
                self.fleet_done.add(name.rsplit("/", 1)[0])
                self.resume()

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        got = statuses(msg)
        self.peers.update(got)
        for _, _, values in got.values():   # flight start times of plants, this one's too
            if "started_at" in values:
                self.plants_started.add(float(values["started_at"]))

    def earlier_plant(self) -> bool:
        """Has a plant that started its flight before this one been heard of? Discovery
        has no bound (a missed announcement waits for the next, 3 s later), so two plants
        can both start; the one that started later yields, whichever sees it first."""
        return any(t < self.started_at for t in self.plants_started if t != self.started_at)

    # ---- start-up ----------------------------------------------------------------------
    def other_publishers(self, topic: str) -> list[str]:
        """Nodes publishing `topic`, less this node's own publisher: by count, not by name,
        since a second plant is usually called plant_node too."""
        names = [endpoint_name(i) for i in self.get_publishers_info_by_topic(topic)]
        if full_name(self) in names:
            names.remove(full_name(self))
        return names

    def waiting_for(self) -> str | None:
        """Why the flight cannot start yet, or None."""
        if self.odom_pub.get_subscription_count() < self.min_subs:
            return f"{self.odom_pub.get_subscription_count()} of {self.min_subs} odom subscribers"
        if self.min_subs and self.cmd_source.publisher_count() < 1:
            return "a cmd_wrench publisher"
        own = self.health.waiting_for()
        if own:
            return "links " + ", ".join(own)
        if self.wait_for_recorder and self.count_publishers(PROGRESS_TOPIC) < 1:
            return "the recorder"
        # the nodes named, and any other the graph shows publishing diagnostics: a node
        # still starting may not be in this plant's graph yet, so the list is what counts
        names = list(dict.fromkeys(self.wait_for_nodes + self.other_publishers(self.health.topic)))
        for name in names:
            if self.peers.get(name, (None, ""))[1] != READY:
                return f"{name} ({self.peers.get(name, (None, 'no status yet'))[1]})"
        for f in self.followers:
            st = self.peers.get(f"{f}/plant_node")
            if st is None or "armed" not in st[2]:
                return f"the follower {f}/plant_node ({st[1] if st else 'no status yet'})"
        reports = {name: reported_endpoints(self.peers[name][2]) for name in names}
        reports[full_name(self)] = self.health.endpoints()
        return topology_waiting(reports)

    def try_start(self) -> None:
        """Publish sample 0 once every link is matched (health.py) and has stayed so for
        start_settle s; refuse to fly beside a second plant or with two command sources;
        fail the run after start_timeout."""
        now = time.monotonic()
        if self.refuse_second_plant():
            return
        why = self.waiting_for()
        if why is None and self._ready_at is None:
            self._ready_at = now
        elif why is not None:
            self._ready_at = None
        # and never before DISCOVERY_S after creation: a second plant must have seen the first
        if why is None and now - self._ready_at >= self.settle and now - self._created >= DISCOVERY_S:
            sources = self.get_publishers_info_by_topic(self.cmd_source.doorbell.topic_name)
            if len(sources) > 1:
                self.fail(f"{len(sources)} publishers on cmd_wrench ({', '.join(map(endpoint_name, sources))}): "
                          "exactly one controller may command the vehicle")
                return
            if sources:
                self.cmd_source.source = bytes(sources[0].endpoint_gid)
            self.started = True
            self.started_at = time.time()
            self.health.set("started_at", repr(self.started_at))
            self._last_tick = now
            if self.clock_role == "follow":     # sample 0 goes out with the leader's tick 0
                self.health.set("armed", "1")
                self.health.publish(force=True)
                self._blocked, self._blocked_at = True, now
                self.resume()
            else:
                self.publish_sample()
        elif now - self._created > self.start_timeout:
            self.fail(f"not started after {self.start_timeout} s: waiting for {why}")

    def own_topics(self) -> tuple:
        """The topics only this plant may publish: odom, and /clock unless it follows one."""
        return (self.odom_pub.topic_name,) if self.clock_role == "follow" else ("/clock", self.odom_pub.topic_name)

    def refuse_second_plant(self) -> bool:
        """Before the flight: fail if /clock or odom has another publisher. In flight: fail
        if a plant that started earlier is heard of (earlier_plant)."""
        for topic in self.own_topics():
            others = self.other_publishers(topic)
            if others and (not self.started or self.earlier_plant()):
                self.fail(f"{topic} already has a publisher ({', '.join(others)}): one plant per "
                          "namespace and one clock")
                return True
        return False

    def watch_publishers(self) -> None:
        """In flight: yield to an earlier plant (refuse_second_plant); warn once for each
        other publisher of /clock or odom (any node can publish)."""
        if self.refuse_second_plant():
            return
        for topic in self.own_topics():
            for name in self.other_publishers(topic):
                if (topic, name) not in self._warned_publishers:
                    self._warned_publishers.add((topic, name))
                    self.health.count(f"second publisher on {topic}")
                    self.get_logger().warn(f"{name} also publishes {topic}")

    def in_flight(self) -> bool:
        """True between sample 0 and the end; before it, one attempt to start the flight."""
        if self.done:
            return False
        if not self.started:
            self.try_start()
            return False
        return True

    # ---- timers ----------------------------------------------------------------------
    def fly_failsafe(self) -> None:
        """Lockstep: step the failsafe as far as the recorder window allows."""
        while not self.done and not self._blocked:
            self.advance(self.failsafe_cmd())

    def on_watchdog(self) -> None:
        if not self.in_flight():
            return
        self.watch_publishers()
        if self.done:
            return
        if self._blocked:
            why = self.may_publish()
            if why == "the recorder" and self.count_publishers(PROGRESS_TOPIC) < 1:
                self.fail(f"the recorder is gone at t={self.sim.t:.2f} s: nothing records the flight")
            elif why == "the clock" and self.started and self.count_publishers("/clock") < 1:
                self.fail(f"the fleet's clock is gone at t={self.sim.t:.2f} s (its leader plant ended)")
            elif why == "the fleet":
                for f in self.followers:   # a follower that vanished without an outcome
                    if f not in self.fleet_done and self.count_publishers(f"{f}/ground_truth/cmd_wrench") < 1:
                        self.get_logger().warn(f"the follower {f} is gone at t={self.sim.t:.2f} s")
                        self.fleet_done.add(f)
                self.resume()
            if not self.done and self._blocked and time.monotonic() - self._blocked_at > self.start_timeout:
                self.fail(f"waited {self.start_timeout} s at t={self.sim.t:.2f} s for {why}")
            return
        if self.failsafe_at is not None:
            self.fly_failsafe()
            return
        if time.monotonic() - self.publish_times[-1] > self.timeout:
            self.deadline_misses += 1
            self.engage_failsafe(f"no valid cmd_wrench for t={self.sim.t:.2f} s within {self.timeout} s")
            self.fly_failsafe()

    def on_tick(self) -> None:
        if not self.in_flight():
            return
        now = time.monotonic()
        if self.cmd_ns is None and self.failsafe_at is None:
            # like an offboard mode that needs a setpoint stream before it is entered:
            # sample 0 waits for the controller's first command (its first answer pays
            # one-time costs), for step_timeout at most
            self._last_tick = now
            if now - self.publish_times[0] <= self.timeout:
                return
            self.deadline_misses += 1
            self.engage_failsafe(f"no first cmd_wrench within {self.timeout} s")
        if now - self._last_tick > 1.5 * self.Ts:
            self.overruns += 1
            if now - self._last_overrun_log > 1.0:
                self._last_overrun_log = now
                self.get_logger().warn(f"overrun at t={self.sim.t:.2f} s: {1e3 * (now - self._last_tick):.1f} ms "
                                       f"since the last tick ({self.overruns} overruns)")
        self._last_tick = now
        if self.sim.k % 100 == 0:
            self.watch_publishers()
            if self.done:
                return
        if self.failsafe_at is None:
            if self.ns() - self.cmd_ns > M.step_ns(1, self.Ts) * round(self.command_timeout / self.Ts):
                self.deadline_misses += 1
                self.engage_failsafe(f"no valid cmd_wrench for {self.command_timeout} s")
        self.advance(self.cmd if self.failsafe_at is None else self.failsafe_cmd())


def main(args=None):
    return run_node(PlantNode, args)
