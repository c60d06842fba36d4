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
"""plant_node: the simulator on ROS, and the vehicle's flight controller.

pub: /clock, odom (measured), ground_truth/odom, ground_truth/disturbance,
ground_truth/cmd_wrench (the command applied to each sample), diagnostics;
sub: cmd_wrench (from one publisher, source_lock.py), recorder/progress, diagnostics.

The node is wiring: parameters from PARAMS, the physics in rmfc_ros.plant.simulator, the
flight's state machine and outcome in sim_node.supervisor, how it steps in
sim_node.stepping (one stepper per time mode, chosen once: lockstep, realtime, fleet
leader, fleet follower), when it may start in sim_node.start_gate. The outcome goes into
the last diagnostics status (so the bag) and the exit status (1 for a failed run).
"""
from __future__ import annotations

import json

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from rmfc_ros.core.flight_args import FLIGHT_DEFAULTS as D
from rmfc_ros.core.flight_args import FLIGHT_HELP as H
from rmfc_ros.core.flight_args import MAX_DURATION, MODES, flight_seconds
from rmfc_ros.core.scenario import DEFAULT_SCENARIO, load_scenario
from rmfc_ros.core.timebase import n_samples
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, load_trajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, PLANTS, load_vehicle
from rmfc_ros.plant.simulator import Simulator
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.decode import UNNAMED
from rmfc_ros.ros.health import Health, full_name
from rmfc_ros.ros.inputs import wrench_input
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import (
    FRAME_PARAMS,
    LIMIT_PARAMS,
    REALTIME_PARAMS,
    Param,
    declare_params,
    frames_from_params,
    limits_from_params,
    live_parameters,
)
from rmfc_ros.ros.qos import LATCHED_MANY_QOS, LOOP_QOS, PROGRESS_TOPIC, clock_subscription
from rmfc_ros.ros.source_lock import SingleSource
from sim_node.outputs import PlantOutputs
from sim_node.peers import Peers
from sim_node.start_gate import StartGate
from sim_node.stepping import (
    FleetHold,
    FollowerStepper,
    LeaderClock,
    LockstepStepper,
    PlantLoop,
    RealtimeStepper,
    RecorderWindow,
)
from sim_node.supervisor import INFRASTRUCTURE, FlightSupervisor, Outcome

CLOSE_WAIT = 0.15
# [s] the same after a signal: the recorder, signalled with it (a launch's Ctrl-C), is still
# there to take the "interrupted" status, and under load 0.15 s was too short for its ack
INTERRUPTED_WAIT = 1.0
# realtime: the graph is read for foreign publishers every this many ticks (lockstep: on
# the watchdog timer, every 0.1 s wall at most); about 10 graph queries, 0.1 ms each
WATCH_EVERY = 10
NAME_WAIT = 1.0      # [s] wall: how long lockstep waits for the graph to name an intruder

PARAMS = (
    Param("scenario", DEFAULT_SCENARIO, "scenario name or YAML path"),
    Param("vehicle", DEFAULT_VEHICLE, "vehicle name or YAML path (config/vehicles), or rotorpy:<name>"),
    Param("plant", D["plant"], H["plant"], choices=tuple(PLANTS)),
    Param("trajectory", DEFAULT_TRAJECTORY, "the flight's trajectory (its duration is the flight's unless "
          "`duration` is set)"),
    Param("mode", D["mode"], H["mode"], choices=MODES),
    Param("duration", D["duration"], H["duration"], (0.0, MAX_DURATION)),
    Param("period", 0.01, "control period [s]", (0.001, 0.1)),
    Param("step_timeout", 2.0, "lockstep: wall seconds of waiting (for a command or the recorder) after "
          "which the plant warns, naming stopped peers, and again every as many; realtime: wall seconds "
          "sample 0 waits for the first command", (0.001, 60.0), live=True),
    # 0.2 s: a held wrench holds its torques too, so the tilt error grows with the square
    # of the hold (measured: held 0.5 s from t = 2 s of the square the vehicle reached
    # 2.2 m/s; 0.2 s stays below 1 m/s). PX4's 1 s (COM_OF_LOSS_T) is for setpoints.
    Param("command_timeout", 0.2, "realtime: sim seconds a command stays valid after its stamp",
          (0.001, 10.0), live=True),
    Param("failsafe_duration", 0.5, "sim seconds flown on the failsafe before the run ends", (0.0, 600.0),
          live=True),
    Param("noise_seed", D["noise_seed"], H["noise_seed"], (-1, 2 ** 31 - 1)),
    Param("wait_for_subscribers", 1, "odom subscribers to wait for", (0, 100)),
    Param("wait_for_nodes", "", "comma-separated nodes (relative to this namespace) whose diagnostics "
          "must say their links are matched before the flight"),
    Param("clock", "publish", "publish: this plant's /clock; follow: step on the fleet leader's (lockstep)",
          choices=("publish", "follow")),
    Param("fleet", "", "leader of a fleet: comma-separated namespaces of the follower plants to keep in "
          "step (e.g. /uav2,/uav3)"),
    Param("wait_for_recorder", False, "lockstep: pause for the recorder (recorder/progress), and start only "
          "once it is up"),
    Param("start_timeout", 30.0, "wall time to wait for them [s]", (0.1, 3600.0)),
    Param("abort_distance", 100.0, "distance from the origin that ends the run as diverged [m]", (1.0, 1e6),
          live=True),
    Param("start_settle", 0.5, "wait after every link is matched [s]", (0.0, 60.0)),
    Param("foreign_publishers", "stop", "a publisher on a loop topic (odom, ground truth, /clock, cmd_wrench, "
          "reference, disturbance, recorder progress, diagnostics) that the flight did not start with: stop "
          "ends the run as an infrastructure failure naming it (realtime: after the failsafe), and the flight "
          "starts only with one publisher per loop topic; warn logs it once and leaves it to the gates",
          choices=("stop", "warn")),
    Param("timing_file", "", "JSON file to write the wall times of samples and command latencies to at "
          "exit; empty = none"),
    *FRAME_PARAMS, *LIMIT_PARAMS, *REALTIME_PARAMS)


class PlantNode(Node):
    def __init__(self, **kw):
        super().__init__("plant_node", **kw)
        cfg = self.cfg = declare_params(self, PARAMS)
        self.limits, setters = limits_from_params(self)
        self.frames = frames_from_params(self)
        self.followers = [("/" + f.strip().strip("/")) for f in cfg.fleet.split(",") if f.strip()]
        follows = cfg.clock == "follow"
        if (self.followers or follows) and cfg.mode != "lockstep":
            raise ValueError("a fleet (clock:=follow or fleet:=...) flies in mode lockstep")
        if self.followers and follows:
            raise ValueError("a follower (clock:=follow) cannot lead a fleet (fleet:=...)")
        self.sim, self.duration = self._simulator(cfg)
        self.sup = FlightSupervisor(cfg.failsafe_duration, cfg.abort_distance, self.limits)
        self.health = Health(self, stamp=lambda: self.loop.ns())
        for what in ("scenario", "vehicle", "trajectory"):    # what flew, for the bag's readers (plots)
            self.health.set(what, getattr(cfg, what))
        self.out = PlantOutputs(self, self.sim, self.frames, follows, self.summary)
        self.cmd_source = SingleSource(self, WrenchStamped, "cmd_wrench", LOOP_QOS, self.on_cmd)
        self.health.watch(self.cmd_source)
        self.loop = PlantLoop(self.sim, n_samples(self.duration, cfg.period) - 1, self.sup, self.out)
        self.gate = StartGate(self, cfg, self.followers, follows,      # a failed start, a second plant:
                              lambda why: self.loop.end(Outcome(INFRASTRUCTURE, why)))     # the stack's failure
        self.peers = Peers(full_name(self), self.gate.peers,
                           lambda: [f"{ns.rstrip('/')}/{n}" for n, ns in self.get_node_names_and_namespaces()],
                           self.gate.publishers)
        self.stepper = self._stepper(cfg, follows)
        self._signal = None            # the signal that interrupted the run (interrupted())
        self.create_subscription(DiagnosticArray, "diagnostics", self.gate.on_status, LATCHED_MANY_QOS)
        setters.update({"step_timeout": lambda v: setattr(self.stepper, "step_timeout", v),
                        "command_timeout": lambda v: setattr(self.stepper, "command_timeout", v),
                        "failsafe_duration": lambda v: setattr(self.sup, "failsafe_duration", v),
                        "abort_distance": lambda v: setattr(self.sup, "abort_distance", v)})
        live_parameters(self, PARAMS, setters)
        if cfg.mode == "lockstep":
            # start-up checks and the deadline watchdog; a timer firing every few steps
            # costs the loop an executor pass, so a quarter of the timeout, at most 0.1 s
            self.create_timer(max(0.001, min(0.1, cfg.step_timeout / 4)), self.on_watchdog)
        else:
            # the start gate every 0.1 s as in lockstep (asked at 100 Hz it took a fifth of
            # a core while the stack settled); the 100 Hz tick from the start on (start())
            self.start_timer = self.create_timer(0.1, self.on_start_timer)

    def _simulator(self, cfg) -> tuple:
        try:
            sc = load_scenario(cfg.scenario)
            sc = sc.with_seed(cfg.noise_seed) if cfg.noise_seed >= 0 else sc
            duration = flight_seconds(cfg.duration, load_trajectory(cfg.trajectory))
            return Simulator(sc, load_vehicle(cfg.vehicle), cfg.period, cfg.plant), duration
        except ConfigError as e:
            raise ValueError(str(e)) from None

    def _stepper(self, cfg, follows: bool):
        """The time mode's stepper and the holds of its loop, chosen once."""
        def present(topic):
            return lambda: self.count_publishers(topic) >= 1
        if cfg.mode == "realtime":
            return RealtimeStepper(self.loop, cfg.step_timeout, cfg.command_timeout, self.get_logger().warn,
                                   lambda: self.cmd_source.publisher_name(self.cmd_source.source))
        if cfg.wait_for_recorder:
            self.window = RecorderWindow(cfg.period, present(PROGRESS_TOPIC))
            self.loop.holds.append(self.window)
            self.create_subscription(Clock, PROGRESS_TOPIC, self.on_progress, LOOP_QOS)
        if self.followers:
            self.fleet = FleetHold(self.followers, cfg.period,
                                   lambda f: self.count_publishers(f"{f}/ground_truth/cmd_wrench") >= 1,
                                   self.get_logger().warn)
            self.loop.holds.append(self.fleet)
            for f in self.followers:
                self.create_subscription(WrenchStamped, f"{f}/ground_truth/cmd_wrench",
                                         (lambda name: lambda m: self.on_follower_applied(name, m))(f), LOOP_QOS)
                self.create_subscription(DiagnosticArray, f"{f}/diagnostics", self.on_follower_status,
                                         LATCHED_MANY_QOS)
        kind = LockstepStepper
        if follows:
            self.tick = LeaderClock(present("/clock"))
            self.loop.holds.append(self.tick)
            clock_subscription(self, self.on_clock)
            kind = FollowerStepper
        return kind(self.loop, cfg.step_timeout, lambda: self.cmd_source.publisher_count() >= 1, self.peers,
                    self.get_logger().warn)

    def loop_topics(self) -> list[str]:
        """The topics a lockstep sample goes round: what peers.Peers watches in flight."""
        topics = [self.out.odom_pub.topic_name, self.cmd_source.doorbell.topic_name,
                  self.resolve_topic_name("disturbance"), self.resolve_topic_name("reference")]
        if self.cfg.clock == "publish":
            topics.append("/clock")
        if self.cfg.wait_for_recorder:
            topics.append(self.resolve_topic_name(PROGRESS_TOPIC))
        return topics

    def watched_topics(self) -> list[str]:
        """The loop topics and the rest of what the plant's flight is judged by: the ground
        truth and diagnostics (where the outcome goes)."""
        out = self.out
        clock = ["/clock"] if self.cfg.clock == "follow" else []     # a follower's: the leader's alone
        return [*self.loop_topics(), *clock, out.truth_pub.topic_name, out.dist_pub.topic_name,
                out.applied_pub.topic_name, self.health.topic]

    # ---- inputs ----------------------------------------------------------------------------
    def on_cmd(self, msg: WrenchStamped) -> bool:
        """A cmd_wrench from the source (SingleSource); True if it was taken."""
        if self.sup.ended:
            return False
        got = wrench_input(msg, self.limits, self.frames)
        if isinstance(got, str):
            if self.started:
                self.stepper.on_invalid(M.to_ns(msg.header.stamp), got)
            return self.health.refuse("cmd_wrench", got)
        if not self.started:
            return self.health.refuse("cmd_wrench", "before the flight")
        why = self.stepper.on_command(*got)
        return True if why is None else self.health.refuse("cmd_wrench", why)

    def on_progress(self, msg: Clock) -> None:
        self.window.record(M.to_ns(msg.clock))
        self.loop.resume()

    def on_clock(self, msg: Clock) -> None:
        """Follower: the leader's tick k lets this plant's sample k out."""
        self.tick.record(M.to_ns(msg.clock))
        if self.started:
            self.loop.resume()

    def on_follower_applied(self, follower: str, msg: WrenchStamped) -> None:
        self.fleet.record(follower, M.to_ns(msg.header.stamp))
        self.loop.resume()

    def on_follower_status(self, msg: DiagnosticArray) -> None:
        """Leader: a follower's readiness ("armed") and its end (an outcome)."""
        for name, (_, _, values) in self.gate.on_status(msg).items():
            if "outcome" in values:
                self.fleet.done.add(name.rsplit("/", 1)[0])
                self.loop.resume()

    # ---- timers ----------------------------------------------------------------------------
    def in_flight(self) -> bool:
        """True between sample 0 and the end; before it, one attempt to start the flight."""
        if not self.started and not self.sup.ended and self.gate.ready():
            self.start()
            return False
        return self.started and not self.sup.ended

    def start(self) -> None:
        self.sup.start()
        self.peers.start(self.loop_topics(), self.watched_topics())
        self.health.set("started_at", repr(self.gate.started_at))
        if isinstance(self.stepper, FollowerStepper):
            self.health.set("armed", "1")
            self.health.publish(force=True)
        if self.cfg.mode == "realtime":
            self.create_timer(self.cfg.period, self.on_tick)
        self.stepper.start()

    def watch(self) -> bool:
        """In flight, every WATCH_EVERY: a second plant (the start gate), a peer gone
        (realtime; lockstep asks while it waits), then the sources of the watched topics.
        False if the run ended."""
        if not self.gate.watch():
            return False
        lost = self.peers.gone() if self.cfg.mode == "realtime" else None   # lockstep: in its waits
        if lost is not None:
            self.stepper.on_incident(f"at t={self.sim.t:.2f} s {lost}")
            return not self.sup.ended
        if self.cfg.foreign_publishers == "stop":
            found = self.peers.first_intruder(NAME_WAIT if self.cfg.mode == "lockstep" else 0.0)
            if found is None:
                return True
            topic, name = found
            self.sup.amend_reason(UNNAMED, name)    # realtime: a node named after its failsafe engaged
            self.stepper.on_incident(f"at t={self.sim.t:.2f} s {name} also publishes {topic}: one publisher "
                                     "per loop topic (foreign_publishers)")
            return not self.sup.ended
        for topic, name in self.peers.new_intruders():
            self.health.count(f"second publisher on {topic}")
            self.get_logger().warn(f"{name} also publishes {topic}")
        return True

    def on_watchdog(self) -> None:
        if self.in_flight() and self.watch() and not self.sup.ended:
            self.stepper.on_timer()

    def on_start_timer(self) -> None:     # realtime, until the start: then the 100 Hz tick (start())
        if not self.in_flight() and (self.started or self.sup.ended):
            self.destroy_timer(self.start_timer)

    def on_tick(self) -> None:
        if not self.in_flight():
            return
        if self.sim.k % WATCH_EVERY == 0 and not self.watch():
            return
        self.stepper.on_timer()

    # ---- records ---------------------------------------------------------------------------
    @property
    def started(self) -> bool:
        return self.sup.state != "waiting"

    @property
    def done(self) -> bool:     # a plant refusing a second one stays in the graph a moment
        return self.sup.ended and self.gate.clock() >= self.gate.linger_until

    @property
    def failed(self) -> str | None:
        """Why the run failed, or None (running, or it flew)."""
        o = self.sup.outcome
        return None if o is None or o.ok else o.reason

    @property
    def n_steps(self) -> int:
        return self.loop.n_steps

    def stepping_time(self) -> float:
        return self.loop.stepping_time()

    def summary(self) -> dict:
        """What the last status says beside the outcome: samples, duration, period, counters."""
        return {"samples": self.sim.k + 1, "duration": self.duration, "period": self.cfg.period,
                "stepping_s": self.stepping_time(), **self._counters()}

    def _counters(self) -> dict:
        return {**self.stepper.counters(), "foreign_commands": self.cmd_source.foreign,
                "unattributed_commands": self.cmd_source.unattributed}

    def timing(self) -> dict:
        """The run summary: steps, outcome, failsafe, the counters, the monotonic time [s]
        of each sample's odom and, in realtime, each odom -> cmd_wrench latency [s]."""
        o = self.sup.outcome
        return {"steps": self.sim.k, "stepping_s": self.stepping_time(), "failed": self.failed,
                "outcome_kind": o.kind if o else None, "failsafe_t": self.sup.failsafe_at,
                "rejected": dict(self.health.counts), "publish_times": self.loop.publish_times,
                "latencies": self.stepper.latencies, "duration": self.duration, **self._counters()}

    def interrupted(self, signal_name: str) -> None:
        """SIGINT or SIGTERM (run_node): the run ends here as an infrastructure failure,
        with its outcome in the last status and the timing file, as any other ending."""
        self._signal = signal_name
        when = f"at t={self.sim.t:.2f} s" if self.started else "before the flight"
        self.loop.end(Outcome(INFRASTRUCTURE, f"interrupted by {signal_name} {when}"))

    def close(self) -> None:
        """Flush the last status and ground truth to their readers (CLOSE_WAIT s in all, so a
        failed run still exits at once: a reader that died never acknowledges), write the
        timing file."""
        self.out.flush(CLOSE_WAIT if self._signal is None else INTERRUPTED_WAIT)
        self.cmd_source.destroy()
        if self.cfg.timing_file:
            with open(self.cfg.timing_file, "w") as f:
                json.dump(self.timing(), f)


def main(args=None):
    return run_node(PlantNode, args)
