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
"""A trajectory template: copy to rmfc_ros/core/trajectories/<kind>.py; the registry finds
it by KIND (`--trajectory <kind>`, a preset YAML `kind: <kind>`). A frozen dataclass
whose fields are the YAML's keys (each checked), a `duration` [s] (the flight's), and
sample(t) -> Reference with position, velocity, acceleration [m, m/s, m/s^2] (3,) and
yaw [rad] with its rates. Start at the origin at rest: the vehicle does."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.trajectories.base import Reference, Trajectory
from rmfc_ros.core.validation import require_positive


@dataclass(frozen=True)
class BobTrajectory(Trajectory):
    """Up and down: z = height (1 - cos(2 pi t / period)) / 2 [m], x = y = 0, yaw 0."""

    KIND = "bob"
    height: float = 1.0
    period: float = 8.0
    duration: float = 16.0

    def __post_init__(self):
        for k in ("height", "period", "duration"):
            require_positive(f"bob.{k}", getattr(self, k))

    def sample(self, t: float) -> Reference:
        w = 2.0 * math.pi / self.period
        h = self.height / 2.0
        return Reference(t=t, position=np.array([0.0, 0.0, h * (1.0 - math.cos(w * t))]),
                         velocity=np.array([0.0, 0.0, h * w * math.sin(w * t)]),
                         acceleration=np.array([0.0, 0.0, h * w * w * math.cos(w * t)]))
