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
"""Sample times. Stamps are integer nanoseconds, t_k = k * round(Ts * 1e9) ns, and every
time in seconds is derived from them, so the headless loop and the ROS nodes (whose
stamps are integer ns) compute the same floats."""


# The highest SCHED_FIFO priority a realtime flight's loop may take: 99 is the kernel's own
# (migration and watchdog threads). Flight checks it, rmfc_ros.ros.realtime applies it.
MAX_PRIORITY = 98
# realtime: the share of a flight's periods that may be late (a tick that overran, or a
# sample whose command had not come by the next tick) before the run does not count as
# flown at its rate: the plant ends it as the machine's failure, rmfc score as INCOMPLETE
# (a controller relayed 60 ms late was 590 of 600 late; a quiet 2-core machine stays under 1 %)
REALTIME_BUDGET = 0.05


def step_ns(k: int, Ts: float) -> int:
    return k * int(round(Ts * 1e9))


def step_time(k: int, Ts: float) -> float:
    return step_ns(k, Ts) * 1e-9


def n_samples(duration: float, Ts: float) -> int:
    """Samples of a flight of `duration` [s] at period Ts [s], both ends included: the
    plant publishes t_0 .. t_n, n = round(duration / Ts). The one rule of when a flight
    is over, for every route (the headless and batched loops, the plant node, rmfc score)."""
    return int(round(duration / Ts)) + 1


# [s] how far inside a substep its ends are taken for the forcing (substep_times)
ONE_SIDED = 1e-9


def just_after(t: float) -> float:
    """t [s] on the nanosecond grid plus ONE_SIDED: where a substep starting at t samples
    the forcing (its right-hand limit)."""
    return round(t * 1e9) * 1e-9 + ONE_SIDED


def substep_times(t: float, dt: float, n: int) -> list[tuple[float, float, float]]:
    """(start, middle, end) [s] of each of the n RK4 substeps of [t, t + dt], from integer
    nanoseconds (9.99 + 0.005 + 0.005 in floats is 10.000000000000002), the ends taken
    ONE_SIDED inside the substep. A forcing that jumps at a stage time (eq. 38's gust at
    t = 10 s, 10 < t <= 30) is then integrated with its one-sided limits: the first substep
    of the gust sees it at its start (sampled at 10 s exactly it was 0: a sixth of that
    substep's gust was lost), the last still-air one does not at its end. A continuous
    forcing moves by its rate times 1 ns."""
    t_ns, half_ns = round(t * 1e9), dt * 1e9 / (2 * n)

    def at(j):
        return round(t_ns + j * half_ns) * 1e-9
    return [(at(2 * i) + ONE_SIDED, at(2 * i + 1), at(2 * i + 2) - ONE_SIDED) for i in range(n)]
