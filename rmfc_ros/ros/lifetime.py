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
"""A node's process lifetime: the executor that spins it, main() (init, spin, close,
bounded teardown), and how a run's nodes leave the graph."""
from __future__ import annotations

import ctypes
import faulthandler
import gc
import os
import signal
import sys
import threading
import time
from contextlib import contextmanager
from typing import Protocol

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import EXECUTORS, PARENT_PID, Terminated, default_environment
from rmfc_ros.ros.realtime import RealtimeScheduling

# After a node's own close() (bag closed, timing written) the middleware's teardown gets
# this long [s]; Fast DDS was seen to spin in rmw_destroy_node for over 40 s after a
# peer vanished, so a node that must exit does so without it (README "Shutdown").
TEARDOWN_TIMEOUT = 0.4
# a teardown stalled with the GIL held ends this much later (_bounded_teardown) [s]
STALL_EXIT = 3.0
# [s] after a signal, how long a node with a linger() (the recorder) may keep spinning for it
LINGER = 1.5


class StackNode(Protocol):
    """What run_node and run_stack ask of a node: a plain rclpy Node, and each of these
    where it has one (every hook is optional; the plant has them all, the recorder
    close and linger). A node that has none just spins until a signal or shutdown.

    done: the node's work is over (the plant, after its flight's last sample): the spin
    ends. failed: why the run failed ("" or None: it did not); run_node prints it and
    exits 1. interrupted(signal name): a SIGINT or SIGTERM ended the spin; the plant
    records it as the run's outcome. linger() -> bool: keep spinning after a signal
    while True, LINGER s at most (the recorder, for the plant's last status). close():
    the node's own end (bag closed, timing written), before the middleware's teardown."""

    done: bool
    failed: str | None

    def interrupted(self, signal_name: str) -> None: ...

    def linger(self) -> bool: ...

    def close(self) -> None: ...


def executor_kind(kind: str | None = None) -> str:
    """`kind`, else $RMFC_EXECUTOR, else "events"; ConfigError for anything else."""
    kind = kind or os.environ.get("RMFC_EXECUTOR", "") or "events"
    if kind not in EXECUTORS:
        raise ConfigError(f"executor {kind!r} must be one of {EXECUTORS} (RMFC_EXECUTOR)")
    return kind


def make_executor(context=None, kind: str | None = None):
    """The executor that spins a run's nodes: `kind`, else $RMFC_EXECUTOR, else "events".

    events: rclpy's EventsExecutor (rclpy.experimental, in Jazzy since rclpy 7.1): a C++
      event queue, no wait set rebuilt per callback -- measured 4-5x less executor cost
      per step than single (bench/stack.py). Lockstep results are the same bit for bit.
    single: rclpy.executors.SingleThreadedExecutor, what a plain rclpy.spin() uses.
    An rclpy without the EventsExecutor falls back to single, saying so on stderr.
    """
    if executor_kind(kind) == "events":
        try:
            from rclpy.experimental import EventsExecutor  # optional: in rclpy from 7.1
        except ImportError:
            print("rmfc_ros: this rclpy has no EventsExecutor; using the SingleThreadedExecutor", file=sys.stderr)
        else:
            return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)


def close_nodes(ex, nodes, context=None) -> None:
    """End a run's nodes so that their endpoints leave the ROS graph now: each node's
    close() (if it has one), the executor's shutdown (it holds their handles in use, so
    destroy_node alone only marks them), destroy_node, the context's shutdown. Without
    the executor's shutdown a run's publishers stay in the graph until the garbage
    collector finds the executor's cycles, and the next plant in the same process sees a
    second /clock or cmd_wrench publisher and refuses to fly."""
    for n in nodes:
        close = getattr(n, "close", None)
        if close:
            close()
    if ex is not None:
        ex.shutdown(timeout_sec=1.0)
    for n in nodes:
        n.destroy_node()
    if context is not None and context.ok():
        rclpy.shutdown(context=context)


@contextmanager
def no_collection_in_flight(resume: bool = True):
    """No cyclic garbage collection while the nodes spin: everything built so far
    (modules, nodes, parameters) is collected once and frozen out of the collector's
    generations, and the collector is off until the end. Measured: a full collection at
    start-up size pauses 15-20 ms, a missed 10 ms period in realtime; what the loop
    allocates is freed by reference counting (messages are refilled, not built, each
    period). resume: at the end, the collector on again and the frozen objects back in its
    generations, for a process that flies again (tests, rmfc table workers: the caller
    collects once its nodes are destroyed); a node's process, which ends with its flight,
    leaves it off through its teardown (a collection of the middleware's objects there was
    the one segfault seen in destroy_node)."""
    was = gc.isenabled()
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        yield
    finally:
        if resume:
            if was:
                gc.enable()
            gc.unfreeze()


@contextmanager
def signals_between_spins():
    """For a run whose nodes spin in this process (stack.inprocess): SIGINT and SIGTERM
    are noted, and the check() yielded raises where the run calls it (after each node is
    made, between two spins, after the teardown): KeyboardInterrupt for SIGINT,
    Terminated for SIGTERM. Python raises KeyboardInterrupt wherever the interpreter is
    when SIGINT comes: inside a callback the EventsExecutor's C++ called, pybind turns it
    into "RuntimeError: Unable to convert call argument" (a traceback, exit 1), or it is
    lost and the flight flies on to exit 0; SIGTERM's default killed the process with the
    bag cut short. Off the main thread, which Python's signal handlers never run in,
    check() does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield lambda: None
        return
    got = []

    def check() -> None:
        if got:
            raise Terminated if got[0] == signal.SIGTERM else KeyboardInterrupt
    previous = {sig: signal.signal(sig, lambda signum, frame: got.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield check
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _bounded_teardown(ex, node, rc: int, name: str) -> None:
    """close() the node, then shut the middleware down within TEARDOWN_TIMEOUT or _exit(rc).
    A stall inside the middleware that holds the GIL (seen: destroy_node spinning at 100 %
    of a core for minutes, the timer below never running) is ended by faulthandler's
    watchdog, a C thread that needs no GIL: it prints where the process stood and exits 1
    (STALL_EXIT s later)."""
    close = getattr(node, "close", None) if node is not None else None
    if close:
        close()       # what must not be lost is written before anything can stall

    def stalled():
        print(f"{name}: the middleware's teardown took over {TEARDOWN_TIMEOUT} s; exiting without it",
              file=sys.stderr, flush=True)
        os._exit(rc)

    t = threading.Timer(TEARDOWN_TIMEOUT, stalled)
    t.daemon = True
    t.start()
    faulthandler.dump_traceback_later(STALL_EXIT, exit=True)
    if ex is not None:
        ex.shutdown(timeout_sec=TEARDOWN_TIMEOUT)
    if node is not None:
        node.destroy_node()
    if rclpy.ok():
        rclpy.shutdown()
    faulthandler.cancel_dump_traceback_later()
    t.cancel()


class Interrupts:
    """SIGINT and SIGTERM for run_node: the first is noted (`got`, its name) and ends the
    spin within one spin_once (0.1 s) with the context still up, so the node can still
    publish how it ended (the plant its outcome) and close. The ending is bounded
    (TEARDOWN_TIMEOUT), so a second signal (a double Ctrl-C, a launch's SIGTERM after its
    SIGINT) is let it finish; a third exits at once. rclpy's own handlers shut the context
    down first: every publish after it failed with an RCLError traceback, and a plant
    stopped mid-flight left no outcome and no timing."""

    def __init__(self):
        self.got = None
        self.count = 0
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._on_signal)

    def _on_signal(self, signum, frame) -> None:
        self.count += 1
        if self.count >= 3:
            os._exit(128 + signum)
        self.got = self.got or signal.Signals(signum).name


PR_SET_PDEATHSIG = 1


def die_with_parent() -> None:
    """Started by an rmfc command (PARENT_PID): the kernel sends this process SIGTERM when
    that parent dies, however it died (kill -9 included), so no node outlives its run
    with its bag open and its publishers on the domain. A parent already gone: SIGTERM now."""
    parent = os.environ.get(PARENT_PID, "")
    if not parent.isdigit():
        return
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    if os.getppid() != int(parent):
        os.kill(os.getpid(), signal.SIGTERM)


def run_node(cls, args=None) -> int:
    """main() of a node: init, spin, destroy, shutdown; a bad parameter exits 2 in one line.
    Once the node exists its REALTIME_PARAMS schedule the process (RealtimeScheduling; a
    refusal is one warning) and the collector is off for the flight (no_collection_in_flight).
    A node with a `done` attribute (the plant at the end of its flight) ends the spin.
    SIGINT or SIGTERM (Interrupts) end it the same way: the node's interrupted(signal
    name), if it has one, says how it ended (the plant: its run failed, exit 1); a node
    with a linger() spins on while it says so (LINGER s at most, a second signal ends it);
    then its close() and the teardown, within TEARDOWN_TIMEOUT."""
    default_environment()
    interrupts = Interrupts()
    die_with_parent()
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as e:  # noqa: BLE001 -- a malformed --ros-args: rcl's message, no traceback
        print(f"{cls.__name__}: error: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    node = ex = None
    rc = 0
    try:
        kind = executor_kind()   # refused before the node exists (a recorder makes its bag)
        node = cls()
        ex = make_executor(kind=kind)
        ex.add_node(node)
        # every thread of the process exists now (the middleware's too): schedule them all
        scheduling = RealtimeScheduling.of_node(node)
        for note in scheduling.apply():
            node.get_logger().warn(note)
        with no_collection_in_flight(resume=False):
            while rclpy.ok() and not getattr(node, "done", False) and interrupts.got is None:
                ex.spin_once(timeout_sec=0.1)
        if interrupts.got is not None and hasattr(node, "interrupted"):
            node.interrupted(interrupts.got)
        if interrupts.got is not None and hasattr(node, "linger"):
            # a node that still has something to take (the recorder, the plant's last status)
            end = time.monotonic() + LINGER
            while rclpy.ok() and node.linger() and time.monotonic() < end and interrupts.count < 2:
                ex.spin_once(timeout_sec=0.05)
        if getattr(node, "failed", None):
            print(f"{cls.__name__}: error: {node.failed}", file=sys.stderr)
            rc = 1
    except (ValueError, ConfigError) as e:
        print(f"{cls.__name__}: error: {e}", file=sys.stderr)
        rc = 2
    except ExternalShutdownException:
        pass
    finally:
        _bounded_teardown(ex, node, rc, cls.__name__)
        # the node has ended: CPython's exit puts SIG_DFL back where a Python handler was,
        # so a signal that came late (a double Ctrl-C) killed the process (exit -2, not its
        # rc); an ignored signal stays ignored
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)
    return rc
