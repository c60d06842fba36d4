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

import pytest

# a ROS install's ament lint tools, or ../shared/ros2-tools/install.sh .venv; else skipped, saying so
ament_pep257 = pytest.importorskip(
    "ament_pep257.main", reason="ament_pep257 is missing: run ../shared/ros2-tools/install.sh .venv "
    "(or source a ROS 2 Jazzy install)")
main = ament_pep257.main

# The project's docstrings open with a summary paragraph that may start with a symbol
# (t, u1, name) and run over lines: D205, D209, D213, D400, D401, D403 and D415 do not
# apply (docs/decisions/0006-ros-tooling.md); everything else ament_pep257 checks does.
PARAGRAPH_SUMMARIES = ['D205', 'D209', 'D213', 'D400', 'D401', 'D403', 'D415']


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = main(argv=['--add-ignore', *PARAGRAPH_SUMMARIES, '--', '.', 'test'])
    assert rc == 0, 'Found code style errors / warnings'
