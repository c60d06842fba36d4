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
"""examples/ as a user runs them, and the API they use (rmfc_ros.api)."""
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.py"))


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_every_example_runs(example):
    p = subprocess.run([sys.executable, str(example)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and p.stdout and not p.stderr, p.stderr[-2000:]


def test_the_wind_example_prints_what_the_api_flies_and_rmfc_wins_its_pairs():
    from rmfc_ros.api import Flight, fly
    example = next(p for p in EXAMPLES if p.name == "compare_under_wind.py")
    out = subprocess.run([sys.executable, str(example)], capture_output=True, text=True, timeout=300).stdout
    assert f"rmfc: ISE={fly(Flight(scenario='wind', controller='rmfc')).ise():.6g} m^2 s" in out
    assert "R-MFC better in 20 of 20" in out


def test_the_api_needs_neither_rclpy_nor_the_experiments_extra():
    code = ("import sys, rmfc_ros.api; "
            "print(sorted(m for m in ('rclpy', 'matplotlib', 'tqdm', 'deap', 'distributed', 'pyarrow') "
            "if m in sys.modules))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr
