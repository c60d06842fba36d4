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
"""Where the package's data files (config/) are: the ament share directory on a ROS
install (colcon), else the source tree beside this package (pip install -e, tests)."""
from __future__ import annotations

from pathlib import Path

import yaml

from rmfc_ros.core.validation import ConfigError


def config_dir() -> Path:
    here = Path(__file__).resolve().parents[2] / "config"
    if here.is_dir():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory("rmfc_ros")) / "config"
    except Exception:  # not on an ament index either: report the expected place
        return here


def yaml_where(e: Exception) -> str:
    """Where a PyYAML error is, as " at line L, column C" (1-based, as editors count), else ""."""
    mark = getattr(e, "problem_mark", None)
    return f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""


def read_mapping(path: Path, what: str) -> dict:
    """The mapping a YAML file holds (empty file: {}); ConfigError naming `what` (e.g.
    "scenario file") for unreadable, invalid or non-mapping content."""
    try:
        data = yaml.safe_load(Path(path).read_text()) or {}
    except OSError as e:
        raise ConfigError(f"{what} {path}: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"{what} {path} is not valid YAML{yaml_where(e)}: "
                          f"{getattr(e, 'problem', None) or str(e).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{what} {path} must hold a mapping")
    return data
