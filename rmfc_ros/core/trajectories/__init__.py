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
"""Trajectories: one module per kind (the classes with a KIND, found here), plus named
YAML presets in config/trajectories/ (`kind:` and that kind's parameters), plus files:

    load_trajectory("figure8")                 a kind with its defaults, or a preset
    load_trajectory("path/to/survey.yaml")     kind + parameters
    load_trajectory("path/to/flight.csv")      time-stamped samples (samples.py)
"""
from __future__ import annotations

import sys
from dataclasses import fields, is_dataclass
from pathlib import Path

from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.registry import defined_here, discover
from rmfc_ros.core.trajectories.base import Reference, Trajectory  # noqa: F401 (the interface)
from rmfc_ros.core.trajectories.samples import SampledTrajectory
from rmfc_ros.core.validation import ConfigError

DEFAULT_TRAJECTORY = "square"
_KINDS: dict | None = None


def check_trajectory(cls, where: str) -> None:
    """A trajectory class against the template (docs/templates/trajectory_template.py): a
    dataclass with a `duration` field that implements sample(t)."""
    if not is_dataclass(cls) or "duration" not in {f.name for f in fields(cls)}:
        raise ConfigError(f"{where}: trajectory {cls.__name__} (KIND {cls.KIND!r}) must be a dataclass with a "
                          "`duration` field (docs/templates/trajectory_template.py)")
    if cls.sample is Trajectory.sample:
        raise ConfigError(f"{where}: trajectory {cls.__name__} (KIND {cls.KIND!r}) does not implement sample(t) "
                          "(docs/templates/trajectory_template.py)")


def kinds() -> dict:
    """kind name -> trajectory class, from the modules of this package, each checked."""
    global _KINDS
    if _KINDS is None:
        _KINDS = discover(sys.modules[__name__], lambda mod: [(c.KIND, c) for c in defined_here(
            mod, lambda c: issubclass(c, Trajectory) and c.KIND)], check_trajectory)
    return _KINDS


def presets_dir() -> Path:
    return config_dir() / "trajectories"


def available_trajectories() -> list[str]:
    """Every name --trajectory accepts: the kinds and the presets."""
    return sorted(set(kinds()) | {p.stem for p in presets_dir().glob("*.yaml")})


def trajectory_from_dict(d: dict, where: str) -> Trajectory:
    d = dict(d)
    kind = d.pop("kind", None)
    if kind not in kinds():
        raise ConfigError(f"{where}: `kind` must be one of {sorted(kinds())}, got {kind!r}")
    try:
        return kinds()[kind].from_dict(d)
    except ConfigError as e:
        raise ConfigError(f"{where}: {e}") from None


def _yaml(path: Path) -> Trajectory:
    return trajectory_from_dict(read_mapping(path, "trajectory file"), f"trajectory file {path}")


def load_trajectory(name_or_path: str = DEFAULT_TRAJECTORY) -> Trajectory:
    """A trajectory by kind, preset name, or the path of a YAML or CSV file."""
    name = str(name_or_path)
    p = Path(name)
    if p.suffix == ".csv":
        if not p.is_file():
            raise ConfigError(f"trajectory file {p} does not exist")
        return SampledTrajectory.from_csv(p)
    if p.suffix in (".yaml", ".yml"):
        if not p.is_file():
            raise ConfigError(f"trajectory file {p} does not exist")
        return _yaml(p)
    preset = presets_dir() / f"{name}.yaml"
    if preset.is_file():
        return _yaml(preset)
    if name in kinds():
        return kinds()[name]()
    raise ConfigError(f"unknown trajectory {name!r} (available: {', '.join(available_trajectories())}, "
                      "or a .yaml / .csv file)")
