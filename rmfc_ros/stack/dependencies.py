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
"""What rmfc_ros needs from PyPI, once, split by use: setup.py's install_requires and
extras read this file (standard library only), package.xml's keys mirror it (tested), and
the commands that need the experiments extra say so in one line when it is missing.

ROS 2 itself (rclpy, the message packages, launch) is not listed: a Jazzy install or the
ros-jazzy-* wheels provide it, and package.xml names it.
"""
from __future__ import annotations

import importlib.util
from dataclasses import dataclass


@dataclass(frozen=True)
class Dependency:
    """pip: the PyPI distributions; module: what Python imports; rosdep: package.xml's key."""

    pip: tuple
    module: str
    rosdep: str


# what the nodes, `rmfc run`, `rmfc score`, `rmfc replay` and `rmfc list` import
CORE = (
    Dependency(("numpy",), "numpy", "python3-numpy"),
    Dependency(("scipy",), "scipy", "python3-scipy"),
    Dependency(("PyYAML",), "yaml", "python3-yaml"),
    Dependency(("mcap",), "mcap", "python3-mcap-pip"),
    Dependency(("mcap-ros2-support",), "mcap_ros2", "python3-mcap-ros2-support-pip"),
    Dependency(("zstandard",), "zstandard", "python3-zstandard-pip"),
)

# `pip install 'rmfc_ros[experiments]'`: rmfc table, tune, sweep and plot, and the rotorpy plant
EXPERIMENTS = (
    Dependency(("matplotlib",), "matplotlib", "python3-matplotlib"),
    Dependency(("tqdm",), "tqdm", "python3-tqdm"),
    Dependency(("deap",), "deap", "python3-deap-pip"),
    Dependency(("dask", "distributed"), "distributed", "python3-dask-distributed-pip"),
    Dependency(("pyarrow",), "pyarrow", "python3-pyarrow-pip"),
    Dependency(("rotorpy",), "rotorpy", "python3-rotorpy-pip"),
)

# package.xml's condition on the experiment keys: `RMFC_EXPERIMENTS=1 rosdep install ...`
EXPERIMENTS_CONDITION = "$RMFC_EXPERIMENTS == 1"


def pip_names(deps) -> list[str]:
    return [name for d in deps for name in d.pip]


def missing_experiments() -> list[str]:
    """The experiments extra's modules this Python cannot import (names, [] = all there)."""
    return [d.module for d in EXPERIMENTS if not _importable(d.module)]


def _importable(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except ImportError:       # a finder that refuses the name
        return False
