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
"""Disturbances a scenario YAML combines, one module each, found by their `KEY`.

Template (every module defines one class with):
    KEY  = "<scenario YAML key>"
    KIND = "acceleration" | "air" | "sensor"
    from_dict(params, seed) -> instance    (validated key by key: an unknown key is an error)
    EXAMPLE = {params}  (optional; {} = the defaults): what the contract tests fly it with
and, by KIND: accel(t) -> (ax, ay, az) [m/s^2] in the world; air(t) -> air velocity (3,)
[m/s] in the world (the vehicle's friction acts on the velocity relative to it);
sensor: reset(), measure(position, eta, v_world, omega) -> the same four, what the
odometry reports (noise, delay). Times t [s].
"""
from __future__ import annotations

import sys
from dataclasses import fields

import numpy as np

from rmfc_ros.core.registry import defined_here, discover
from rmfc_ros.core.validation import ConfigError

# KIND -> the methods a disturbance of that kind has (the template's contract)
KINDS = {"acceleration": ("accel",), "air": ("air",), "sensor": ("reset", "measure")}


def check_contract(cls, where: str) -> None:
    """A ConfigError in one line naming the file and what is missing, for a disturbance
    class that does not meet the template (a KIND, from_dict, its KIND's methods)."""
    kind = getattr(cls, "KIND", None)
    if kind not in KINDS:
        raise ConfigError(f"{where}: disturbance {cls.__name__} (KEY {cls.KEY!r}) has KIND {kind!r}; expected one "
                          f"of {list(KINDS)}")
    missing = [m for m in ("from_dict", *KINDS[kind]) if not callable(getattr(cls, m, None))]
    if missing:
        raise ConfigError(f"{where}: disturbance {cls.__name__} (KEY {cls.KEY!r}, KIND {kind}) has no "
                          f"{', '.join(missing)} (docs/templates/disturbance_template.py)")


class EachOf:
    """The batched form of N disturbances that have none of their own: each vehicle's
    scalar instance, called in turn (accel/air -> (N, 3); measure on (N, 3) arrays row by
    row). Equal to the scalar loop to the bit, at N Python calls a sample: a `batch` class
    (steady_wind.py) is the fast form, not a requirement."""

    def __init__(self, items: list):
        self.items = items

    def accel(self, t: float) -> np.ndarray:
        return np.array([d.accel(t) for d in self.items], float)

    def air(self, t: float) -> np.ndarray:
        return np.array([d.air(t) for d in self.items], float)

    def measure(self, position, eta, v_world, omega):
        rows = [d.measure(*m) for d, *m in zip(self.items, position, eta, v_world, omega)]
        return tuple(np.array(col, float) for col in zip(*rows))


def batch_form(cls):
    """The batched core's form of a disturbance class: its `batch` (a class over the N
    flights' instances), else EachOf."""
    form = getattr(cls, "batch", None)
    return form if callable(form) else EachOf


def _discover() -> dict:
    return discover(sys.modules[__name__], lambda mod: [(c.KEY, c) for c in defined_here(
        mod, lambda c: getattr(c, "KEY", None))], check_contract)


_REGISTRY: dict | None = None


def registry() -> dict:
    """scenario key -> disturbance class."""
    global _REGISTRY
    if _REGISTRY is None:
        _REGISTRY = _discover()
    return _REGISTRY


def params_from_dict(cls, d, where: str) -> dict:
    """The keyword arguments of dataclass `cls` from a mapping, every key checked."""
    if d is None:
        d = {}
    if not isinstance(d, dict):
        raise ConfigError(f"{where} must be a mapping of parameters, got {d!r}")
    names = [f.name for f in fields(cls) if f.init and not f.name.startswith("_")]
    unknown = sorted(set(d) - set(names))
    if unknown:
        raise ConfigError(f"{where}: unknown key {unknown[0]!r}; expected one of {names}")
    return dict(d)
