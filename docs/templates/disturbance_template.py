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
"""A disturbance template: copy to rmfc_ros/core/disturbances/<name>.py; a scenario YAML
then names it by KEY as a top-level key with its parameters (`push: {force: 0.5}`, as
config/scenarios/wind.yaml names `wind:`; each checked: an unknown key is one line).
KIND: "acceleration" (accel(t) -> (3,) [m/s^2], world), "air" (air(t) -> air velocity
(3,) [m/s], world: the vehicle's friction acts on the velocity relative to it) or
"sensor" (reset(); measure(position, eta, v_world, omega) -> the same four, as the
odometry reports them); a class that misses its KIND's methods is refused, one line
naming its file. The batched core (rmfc table, sweep, tune) calls each flight's instance
in turn; a `batch` class attribute (a class over the N flights' instances, see
steady_wind.py) is its fast form."""
from __future__ import annotations

from dataclasses import dataclass

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import require_finite


@dataclass
class Push:
    """A constant push `force` [m/s^2] along world x for t_start < t <= t_end [s]."""

    KEY = "push"
    KIND = "acceleration"
    force: float = 0.5
    t_start: float = 5.0
    t_end: float = 10.0

    def __post_init__(self):
        for k in ("force", "t_start", "t_end"):
            setattr(self, k, require_finite(f"push.{k}", getattr(self, k)))

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "Push":
        return cls(**params_from_dict(cls, d, "push"))

    def accel(self, t: float):
        return (self.force, 0.0, 0.0) if self.t_start < t <= self.t_end else (0.0, 0.0, 0.0)
