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
"""Real-time scheduling of a node's process, as ROS control stacks do it (ros2_control's
realtime_tools): SCHED_FIFO for every thread of the process (the executor's and the
middleware's, which carry the loop's messages), memory locked (mlockall: no page fault
stalls a period), an optional CPU affinity. No rclpy import: it is the OS's side.

Where the OS refuses (no CAP_SYS_NICE and RLIMIT_RTPRIO below the priority, no
CAP_IPC_LOCK and RLIMIT_MEMLOCK too small), one line says what was refused and the node
flies at normal priority: a flight never fails for it.

A FIFO thread that never blocks owns its core (the kernel leaves normal tasks 5 % of it,
sched_rt_runtime_us). Every wait in the nodes blocks (executor timeouts, timers); the one
spin found was OpenBLAS's worker handshake, which rmfc_ros/__init__.py turns off.
"""
from __future__ import annotations

import ctypes
import os
import resource
import threading

from rmfc_ros.core.timebase import MAX_PRIORITY
from rmfc_ros.ros.params import REALTIME_PARAMS, declare

MCL_CURRENT, MCL_FUTURE = 1, 2


def parse_cpus(text: str) -> set[int] | None:
    """The CPUs of a `cpus` value ("" = None: any); ValueError in one line."""
    if not text.strip():
        return None
    try:
        cpus = {int(c) for c in text.split(",") if c.strip()}
    except ValueError:
        raise ValueError(f"cpus={text!r} must be comma-separated CPU numbers, e.g. 0,1") from None
    have = os.sched_getaffinity(0) | set(range(os.cpu_count() or 1))
    if not cpus or not cpus <= have:
        raise ValueError(f"cpus={text!r}: this machine has CPUs {','.join(map(str, sorted(have)))}")
    return cpus


def _threads() -> list[int]:
    return [int(t) for t in os.listdir("/proc/self/task")]


def _libc():
    libc = ctypes.CDLL(None, use_errno=True)
    libc.mlockall.argtypes = [ctypes.c_int]
    return libc


# what OpenBLAS builds name their thread-count setter (numpy's and scipy's wheels prefix it)
_BLAS_SETTERS = ("openblas_set_num_threads", "scipy_openblas_set_num_threads", "scipy_openblas_set_num_threads64_")


def one_blas_thread() -> None:
    """Every OpenBLAS this process has loaded to one thread: a process that imported numpy
    before rmfc_ros (a test runner, a user's script) has a worker pool whose handshake
    busy-waits, which at SCHED_FIFO can starve the very worker it waits for."""
    with open("/proc/self/maps") as f:
        libs = {line.split()[-1] for line in f if "openblas" in line.lower() and line.rstrip().endswith(".so")}
    for path in libs:
        lib = ctypes.CDLL(path)
        for name in _BLAS_SETTERS:
            setter = getattr(lib, name, None)
            if setter is not None:
                setter.argtypes = [ctypes.c_int]
                setter(1)
                break


def policy() -> tuple[int, int]:
    """(scheduling policy, priority) of the calling thread: what a test reads back."""
    return os.sched_getscheduler(0), os.sched_getparam(0).sched_priority


class RealtimeScheduling:
    """apply() puts every thread of this process at SCHED_FIFO `priority` (1..98),
    locks memory if `lock_memory`, and pins the process to `cpus`; returns the one-line
    notes of what the OS refused (empty: all of it took). restore() undoes it (an
    in-process run in a long-lived process: tests, table workers). priority 0 with no
    cpus does nothing."""

    def __init__(self, priority: int = 0, lock_memory: bool = True, cpus: str = ""):
        if not 0 <= int(priority) <= MAX_PRIORITY:
            raise ValueError(f"realtime_priority={priority} must be in [0, {MAX_PRIORITY}] (0 = normal scheduling)")
        self.priority, self.lock, self.cpus = int(priority), bool(lock_memory), parse_cpus(cpus)
        self._was = None            # {tid: (policy, priority)} before apply()
        self._affinity = None
        self._locked = False

    def apply(self) -> list[str]:
        notes = []
        if self.cpus is not None:
            self._affinity = os.sched_getaffinity(0)
            for tid in _threads():
                try:
                    os.sched_setaffinity(tid, self.cpus)
                except OSError as e:
                    notes.append(f"cpus {sorted(self.cpus)} refused ({e.strerror}); running on any CPU")
                    break
        if self.priority <= 0:
            return notes
        one_blas_thread()
        self._was = {}
        for tid in _threads():
            try:
                was = (os.sched_getscheduler(tid), os.sched_getparam(tid).sched_priority)
                os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(self.priority))
                self._was[tid] = was
            except ProcessLookupError:      # a thread that ended meanwhile
                continue
            except OSError as e:
                self._unschedule()
                limit = resource.getrlimit(resource.RLIMIT_RTPRIO)[0]
                notes.append(f"realtime_priority {self.priority} refused by the OS ({e.strerror}: needs "
                             f"CAP_SYS_NICE or RLIMIT_RTPRIO >= {self.priority}, which is {limit}); "
                             "running at normal priority")
                return notes
        if self.lock:
            libc = _libc()
            if libc.mlockall(MCL_CURRENT | MCL_FUTURE) == 0:
                self._locked = True
            else:
                err = os.strerror(ctypes.get_errno())
                notes.append(f"lock_memory refused by the OS ({err}: needs CAP_IPC_LOCK or a larger "
                             "RLIMIT_MEMLOCK); memory stays pageable")
        return notes

    def restore(self) -> None:
        """Every thread back to the policy it had, memory unlocked, the affinity it had."""
        self._unschedule()
        if self._locked:
            _libc().munlockall()
            self._locked = False
        if self._affinity is not None:
            for tid in _threads():
                try:
                    os.sched_setaffinity(tid, self._affinity)
                except OSError:
                    pass
            self._affinity = None

    def _unschedule(self) -> None:
        if self._was:
            # threads made since apply() inherited FIFO too: every thread goes back
            pol, prio = self._was.get(threading.get_native_id(), next(iter(self._was.values())))
            for tid in _threads():
                try:
                    os.sched_setscheduler(tid, pol, os.sched_param(prio))
                except OSError:
                    pass
        self._was = None

    @classmethod
    def of_node(cls, node) -> "RealtimeScheduling":
        """From the node's REALTIME_PARAMS (declared here if its class has not)."""
        return cls(*(declare(node, p) for p in REALTIME_PARAMS))

    def __enter__(self):
        self.notes = self.apply()
        return self

    def __exit__(self, *exc):
        self.restore()
        return False
