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
"""The flight supervisor: the plant's flight controller as a state machine, without rclpy.

    waiting --start()--> flying --engage_failsafe()--> failsafe --(failsafe_duration)--> ended
       |                   |                                                           ^
       +--- end() ---------+---- end() (completed, diverged, a peer lost) -------------+

It owns the failsafe law (level, brake, descend: rmfc_ros.core.safety.failsafe_command)
and the outcome, which says what kind of ending it was (docs/architecture.md, "Outcomes"):
- flew: the flight ran to its last sample;
- vehicle failure: the law lost the vehicle (diverged, left abort_distance, or the
  realtime failsafe after commands stopped coming in time): a law's result;
- infrastructure failure: the stack failed the flight (a node lost, the recorder gone,
  a start-up timeout, a second source): never a law's result, a table retries it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.rotations import body_rates_to_euler_rates
from rmfc_ros.core.safety import FailsafeParams, Limits, failsafe_command, landed, saturate_command

FLEW = "flew"
VEHICLE = "vehicle failure"
INFRASTRUCTURE = "infrastructure failure"
WAITING, FLYING, FAILSAFE, ENDED = "waiting", "flying", "failsafe", "ended"


@dataclass(frozen=True)
class Outcome:
    """How a flight ended: kind (FLEW, VEHICLE or INFRASTRUCTURE) and why (empty if it flew)."""

    kind: str
    reason: str = ""

    @property
    def ok(self) -> bool:
        return self.kind == FLEW


class FlightSupervisor:
    """state: WAITING, FLYING, FAILSAFE or ENDED; outcome: None until ENDED.

    failsafe_duration [s sim] flown on the failsafe before the flight ends as failed;
    abort_distance [m] from the origin beyond which the vehicle counts as diverged."""

    def __init__(self, failsafe_duration: float, abort_distance: float, limits: Limits,
                 params: FailsafeParams = FailsafeParams()):
        self.failsafe_duration = failsafe_duration
        self.abort_distance = abort_distance
        self.limits = limits
        self.params = params
        self.state = WAITING
        self.outcome: Outcome | None = None
        self.failsafe_at: float | None = None     # sim time [s] the failsafe engaged
        self.failsafe_reason: str | None = None
        self._failsafe_kind = VEHICLE

    @property
    def ended(self) -> bool:
        return self.state == ENDED

    @property
    def in_failsafe(self) -> bool:
        return self.state == FAILSAFE

    def start(self) -> None:
        if self.state == WAITING:
            self.state = FLYING

    def engage_failsafe(self, t: float, reason: str, kind: str = VEHICLE) -> None:
        """From flying: fly the failsafe law from sim time t [s]; the flight will end as
        `kind` with `reason` once failsafe_duration has passed."""
        if self.state == FLYING:
            self.state, self.failsafe_at, self.failsafe_reason, self._failsafe_kind = FAILSAFE, t, reason, kind

    def amend_reason(self, old: str, new: str) -> None:
        """In the failsafe: replace `old` by `new` in the reason it will end with (a node the
        ROS graph named only after the failsafe engaged). An outcome given is never changed."""
        if self.state == FAILSAFE and self.failsafe_reason:
            self.failsafe_reason = self.failsafe_reason.replace(old, new)

    def end(self, outcome: Outcome) -> Outcome:
        """End the flight (once: a later call keeps the first outcome)."""
        if self.state != ENDED:
            self.state, self.outcome = ENDED, outcome
        return self.outcome

    def judge(self, t: float, x: np.ndarray) -> Outcome | None:
        """After a step to sim time t [s] with state x (16,): end the flight if the vehicle
        diverged (non-finite, or |p| >= abort_distance) or the failsafe has run its time."""
        if not (np.isfinite(x).all() and np.linalg.norm(x[0:3]) < self.abort_distance):
            return self.end(Outcome(VEHICLE, f"the vehicle diverged at t={t:.2f} s"))
        if self.state == FAILSAFE and t - self.failsafe_at >= self.failsafe_duration - 1e-9:
            down = "; the vehicle landed" if landed(x[0:3], x[3:6], self.params) else ""
            return self.end(Outcome(self._failsafe_kind, f"failsafe at t = {self.failsafe_at:.2f} s: "
                                                         f"{self.failsafe_reason}{down}"))
        return None

    def failsafe_command(self, x: np.ndarray, mass: float, inertia: tuple, g: float) -> np.ndarray:
        """The failsafe wrench (4,) [N, N m] for the plant state x (16,): the flight
        controller's own hover-thrust estimate uses the true flying mass [kg]."""
        eta = x[6:9]
        q = np.concatenate((x[0:3], eta))
        q_dot = np.concatenate((x[3:6], body_rates_to_euler_rates(eta, x[9:12])))
        return saturate_command(failsafe_command(q, q_dot, mass, inertia, g, self.params), self.limits)
