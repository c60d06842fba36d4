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
"""The paper's 3D square reference, eq. (36), with closed-form derivatives (docs/paper/READING.md):
one smooth step of height Lr [m] and duration T [s] up at t1 and down at t3 on each
axis. Peak speed 2 m/s, peak acceleration 3.05 m/s^2 for the paper's T = 5 s, Lr = 2 m."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rmfc_ros.core.trajectories.base import Reference, Trajectory, smooth_step
from rmfc_ros.core.validation import ConfigError, require_positive


@dataclass(frozen=True)
class SquareTrajectory(Trajectory):
    """Eq. (36) on x, y and z: sigma up at t1 and down at t3 per axis [s]; yaw 0."""

    KIND = "square"
    T: float = 5.0
    Lr: float = 2.0
    t1: tuple = (5.0, 10.0, 0.0)
    t3: tuple = (25.0, 30.0, 35.0)
    duration: float = 40.0
    offset: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        require_positive("trajectory.T", self.T)
        require_positive("trajectory.duration", self.duration)
        for a in range(3):
            if self.t3[a] < self.t1[a] + self.T:
                raise ConfigError(f"trajectory: axis {a} steps down (t3={self.t3[a]}) before "
                                  f"it has risen (t1+T={self.t1[a] + self.T})")

    def sample(self, t: float) -> Reference:
        pos, vel, acc = np.zeros(3), np.zeros(3), np.zeros(3)
        for a in range(3):
            up = smooth_step(t, self.t1[a], self.T, self.Lr)
            down = smooth_step(t, self.t3[a], self.T, self.Lr)
            pos[a] = self.offset[a] + up[0] - down[0]
            vel[a] = up[1] - down[1]
            acc[a] = up[2] - down[2]
        return Reference(t, pos, vel, acc)
