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
"""The README's ROS 2 route, run as written: the block after `<!-- readme-test: route -->`,
line by line in one bash, from the repository, with the workspace in a temporary
directory (WS). Offline here, two lines run in a stated other form (OFFLINE), and the test
fails if the README's line is no longer the one it replaces."""
import os
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
MARK = "<!-- readme-test: route -->"
# README line (without its comment) -> what runs in its place here, and why
OFFLINE = {
    # rosdep install resolves the ROS keys (rclpy, ...) from rosdistro's sources on the
    # network: here, what rmfc_ros adds to rosdep, its keys and its pip keys' resolution
    "rosdep update && rosdep install --from-paths src --ignore-src -y":
        "rosdep update && rosdep keys --from-paths src --ignore-src > keys.txt"
        " && RMFC_EXPERIMENTS=1 rosdep keys --from-paths src --ignore-src > keys_all.txt"
        " && rosdep resolve $(grep -e '-pip$' keys_all.txt) > resolved.txt",
    # the whole suite is `make test`, which runs this test: here one of its tests, through colcon
    "colcon test --packages-select rmfc_ros && colcon test-result --verbose":
        "colcon test --packages-select rmfc_ros --pytest-args -k test_copyright && colcon test-result --verbose",
}
# a rosdistro index with Jazzy and no repositories, for `rosdep update` without a network
INDEX = """%YAML 1.1
---
distributions:
  jazzy: {distribution: [jazzy/distribution.yaml], distribution_status: active, distribution_type: ros2,
          python_version: 3}
type: index
version: 4
"""
DISTRIBUTION = """%YAML 1.1
---
release_platforms: {debian: [bookworm], ubuntu: [noble]}
repositories: {}
type: distribution
version: 2
"""


def route_lines() -> list[str]:
    text = (REPO / "README.md").read_text()
    block = text[text.index(MARK):].split("```")[1]
    return [line for line in block.splitlines() if line.strip()]


def test_the_readme_route_block_is_there_and_its_offline_lines_are_its_own():
    lines = [re.split(r"\s+#\s", line)[0].strip() for line in route_lines()]
    assert set(OFFLINE) <= set(lines), "the README changed a line this test runs in another form"
    assert lines[0].startswith("make ros2-tools") and any(line.startswith("colcon build") for line in lines)


def test_the_readme_ros_route_runs_as_written(tmp_path, domain):
    if not (REPO / ".venv" / "bin" / "activate").exists():
        pytest.skip("the route starts from the Makefile's .venv, which this checkout does not have")
    (tmp_path / "idx" / "jazzy").mkdir(parents=True)
    (tmp_path / "idx" / "index.yaml").write_text(INDEX)
    (tmp_path / "idx" / "jazzy" / "distribution.yaml").write_text(DISTRIBUTION)
    ws = tmp_path / "ws"
    script = ["set -e"] + [OFFLINE.get(re.split(r"\s+#\s", line)[0].strip(), line) for line in route_lines()]
    env = {**os.environ, "WS": str(ws), "ROS_HOME": str(tmp_path / "ros_home"), "ROS_DOMAIN_ID": str(domain),
           "ROSDISTRO_INDEX_URL": f"file://{tmp_path / 'idx' / 'index.yaml'}", "ROS_PYTHON_VERSION": "3"}
    p = subprocess.run(["bash", "-c", "\n".join(script)], cwd=REPO, env=env, capture_output=True, text=True,
                       timeout=900)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-4000:]
    # rosdep read this package's keys without a system file: the experiments' only when asked
    keys, every = ((ws / f).read_text().split() for f in ("keys.txt", "keys_all.txt"))
    assert "python3-mcap-pip" in keys and "python3-deap-pip" not in keys and "python3-deap-pip" in every
    resolved = (ws / "resolved.txt").read_text()
    assert "#pip" in resolved and all(name in resolved.split() for name in ("mcap", "deap", "pyarrow", "rosbags"))
    # colcon built and tested it in the workspace; the launch flew, and the score of its bag
    assert (ws / "install" / "rmfc_ros" / "lib" / "rmfc_ros" / "plant_node").exists()
    assert "Summary:" in out and "0 errors, 0 failures" in out
    line = next(ln for ln in p.stdout.splitlines() if ln.startswith("bags/wind-rmfc: ISE="))
    assert "(1501 samples, 15.00 s)" in line and "Caught exception in launch" not in out


def test_the_readme_is_short_and_links_every_docs_page_and_only_what_exists():
    import re
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) <= 250
    links = set(re.findall(r"\]\(([^)#]+)", text))
    assert {f"docs/{p.name}" for p in (REPO / "docs").glob("*.md")} <= links
    assert [link for link in links if not link.startswith("http") and not (REPO / link).exists()] == []
    for page in (REPO / "docs").glob("*.md"):        # what moved there links from where it is now
        broken = [link for link in re.findall(r"\]\(([^)#]+)", page.read_text())
                  if not link.startswith("http") and not (page.parent / link).exists()]
        assert broken == [], page.name
