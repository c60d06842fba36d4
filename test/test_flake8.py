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

import subprocess
import sys
from pathlib import Path

import pytest

# a ROS install's ament lint tools, or ../shared/ros2-tools/install.sh .venv; else skipped, saying so
pytest.importorskip(
    "ament_flake8.main", reason="ament_flake8 is missing: run ../shared/ros2-tools/install.sh .venv "
    "(or source a ROS 2 Jazzy install)")
ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    # in a process of its own: flake8 checks files in a forked pool, and a fork of a test
    # worker that started nodes before (DDS and executor threads) can block for ever on a
    # lock one of those threads held (seen: test_flake8 after test_params, 2 runs of 2)
    # the project's line length (120), not ament's 99 (docs/decisions/0006-ros-tooling.md)
    p = subprocess.run([sys.executable, "-m", "ament_flake8.main", "--linelength", "120"], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"code style errors / warnings:\n{p.stdout[-8000:]}{p.stderr[-2000:]}"
