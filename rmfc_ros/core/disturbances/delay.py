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
"""A measurement delay (scenario key `delay`): the odometry of sample k carries the state
of sample k - n (noise included), stamped t_k. A choice: it is stamped as the sample it
is delivered for, so the lockstep protocol (one command per odom stamp) is kept and the
controller does not know its measurement is old, as with an uncompensated sensor lag.
Before n samples exist it repeats the first."""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from rmfc_ros.core.disturbances import params_from_dict
from rmfc_ros.core.validation import ConfigError


@dataclass
class MeasurementDelay:
    """samples: the delay in control periods (integer >= 0)."""

    KEY = "delay"
    KIND = "sensor"
    EXAMPLE = {"samples": 2}   # the contract flights' parameters (test_registries)
    samples: int = 1

    def __post_init__(self):
        if not isinstance(self.samples, int) or isinstance(self.samples, bool) or self.samples < 0:
            raise ConfigError(f"delay.samples must be an integer >= 0, got {self.samples!r}")
        self.reset()

    @classmethod
    def from_dict(cls, d, seed: int = 0) -> "MeasurementDelay":
        return cls(**params_from_dict(cls, d, "delay"))

    def reset(self) -> None:
        self.queue = deque(maxlen=self.samples + 1)

    def measure(self, position, eta, v_world, omega):
        self.queue.append((position, eta, v_world, omega))
        return self.queue[0]


def _delay_batch(items: list[MeasurementDelay]) -> MeasurementDelay:
    """N delays of the same length: one queue of (N, 3) arrays does it."""
    if len({d.samples for d in items}) != 1:
        raise ConfigError("a batch of delays must have the same number of samples")
    return MeasurementDelay(samples=items[0].samples)


MeasurementDelay.batch = staticmethod(_delay_batch)
