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

import importlib
import pkgutil
from pathlib import Path

from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.trajectories.base import Reference, Trajectory  # noqa: F401 (the interface)
from rmfc_ros.core.trajectories.samples import SampledTrajectory
from rmfc_ros.core.validation import ConfigError

DEFAULT_TRAJECTORY = "square"
_KINDS: dict | None = None


def kinds() -> dict:
    """kind name -> trajectory class, from the modules of this package."""
    global _KINDS
    if _KINDS is None:
        _KINDS = {}
        for m in pkgutil.iter_modules(__path__):
            mod = importlib.import_module(f"{__name__}.{m.name}")
            for obj in vars(mod).values():
                if (isinstance(obj, type) and issubclass(obj, Trajectory) and obj.KIND
                        and obj.__module__ == mod.__name__):
                    _KINDS[obj.KIND] = obj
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
