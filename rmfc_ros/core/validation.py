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
"""Parameter checks shared by the core, the nodes and the `rmfc` command.

Every check raises ConfigError with a message naming the parameter, so that a user
mistake is reported in one line instead of a traceback or a NaN command.
"""
from __future__ import annotations

import math


class ConfigError(ValueError):
    """A parameter, gains file or scenario file that the stack refuses."""


def require_finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return v


def require_positive(name: str, value) -> float:
    v = require_finite(name, value)
    if v <= 0.0:
        raise ConfigError(f"{name} must be > 0, got {value!r}")
    return v


def require_nonnegative(name: str, value) -> float:
    v = require_finite(name, value)
    if v < 0.0:
        raise ConfigError(f"{name} must be >= 0, got {value!r}")
    return v


def require_vector(name: str, values, n: int, check=require_finite) -> list[float]:
    """A list of n numbers, each passing `check`; a scalar is broadcast to n entries."""
    if isinstance(values, (int, float)):
        values = [values] * n
    try:
        values = list(values)
    except TypeError:
        raise ConfigError(f"{name} must be a list of {n} numbers, got {values!r}") from None
    if len(values) != n:
        raise ConfigError(f"{name} must have {n} entries, got {len(values)}")
    return [check(f"{name}[{i}]", v) for i, v in enumerate(values)]


def losses(value, where: str, outer: str) -> tuple:
    """A `loses:` mapping ({outer name: {case: why}}: a vehicle file's by law, a law's
    gains file's by vehicle) as sorted (outer name, case, why); the why in words."""
    if not isinstance(value, dict) or not all(isinstance(v, dict) for v in value.values()):
        raise ConfigError(f"{where}: loses must map a {outer} to {{case: why}}, got {value!r}")
    out = []
    for name, cases in value.items():
        for case, why in cases.items():
            if not (isinstance(why, str) and why.strip()):
                raise ConfigError(f"{where}: loses.{name}.{case} must say why, in words")
            out.append((str(name), str(case), why.strip()))
    return tuple(sorted(out))
