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


def step_ns(k: int, Ts: float) -> int:
    return k * int(round(Ts * 1e9))


def step_time(k: int, Ts: float) -> float:
    return step_ns(k, Ts) * 1e-9


def n_samples(duration: float, Ts: float) -> int:
    """Samples of a flight of `duration` [s] at period Ts [s], both ends included: the
    plant publishes t_0 .. t_n, n = round(duration / Ts)."""
    return int(round(duration / Ts)) + 1
