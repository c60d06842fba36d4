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
"""package.xml as rosdep and colcon read it: every dependency a key they resolve."""
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parent.parent
# rosdistro's rosdep/python.yaml keys the package uses (read at commit 000730dc of ros/rosdistro)
ROSDISTRO_PYTHON_KEYS = {"python3-numpy", "python3-scipy", "python3-yaml", "python3-matplotlib", "python3-tqdm",
                         "python3-pytest", "python3-psutil"}
# requirements.txt's distributions -> the key that installs each (None: a build or test tool of
# this venv, or the ROS 2 wheels that stand in for a ROS install)
DISTRIBUTION_KEYS = {"numpy": "python3-numpy", "scipy": "python3-scipy", "PyYAML": "python3-yaml",
                     "matplotlib": "python3-matplotlib", "tqdm": "python3-tqdm", "mcap": "python3-mcap-pip",
                     "mcap-ros2-support": "python3-mcap-ros2-support-pip", "deap": "python3-deap-pip",
                     "dask": "python3-dask-distributed-pip", "distributed": "python3-dask-distributed-pip",
                     "pyarrow": "python3-pyarrow-pip", "rosbags": "python3-rosbags-pip", "pytest": "python3-pytest",
                     "zstandard": "python3-zstandard-pip", "rotorpy": "python3-rotorpy-pip",
                     "psutil": "python3-psutil"}


def _package():
    from catkin_pkg.package import parse_package
    p = parse_package(str(REPO))
    p.validate()
    return p


def test_every_python_dependency_is_a_rosdep_key_and_every_requirement_has_one():
    p = _package()
    ours = yaml.safe_load((REPO / "rosdep" / "rmfc_ros.yaml").read_text())
    keys = {d.name for d in p.exec_depends + p.test_depends}
    python = {k for k in keys if k.startswith("python3-")}
    assert python <= ROSDISTRO_PYTHON_KEYS | set(ours), python - ROSDISTRO_PYTHON_KEYS - set(ours)
    assert set(ours) <= python                         # no key defined that nothing uses
    for key, rule in ours.items():
        assert key.endswith("-pip") and set(rule) == {"debian", "ubuntu"}
    for line in (REPO / "requirements.txt").read_text().split():
        dist = line.split("==")[0]
        # the build, lint and dependency tools themselves (what reads package.xml has no key in it)
        if dist.startswith(("ros-jazzy-", "colcon-")) or dist in ("flake8", "pydocstyle", "rosdep"):
            continue
        assert DISTRIBUTION_KEYS.get(dist) in keys, f"{dist} (requirements.txt) has no key in package.xml"


def test_every_ros_dependency_is_a_package_this_install_has(ros2_env):
    """Each ROS key is in the ament index or (the PyPI wheels) its Python module imports."""
    import subprocess
    import sys
    names = [d.name for d in _package().exec_depends + _package().test_depends if not d.name.startswith("python3-")]
    code = ("import importlib.util, sys\n"
            "from ament_index_python.packages import get_packages_with_prefixes\n"
            "have = set(get_packages_with_prefixes())\n"
            "missing = [n for n in sys.argv[1:] if n not in have and importlib.util.find_spec(n) is None]\n"
            "print(' '.join(missing)); sys.exit(1 if missing else 0)")
    p = subprocess.run([sys.executable, "-c", code, *names], env=ros2_env, capture_output=True, text=True)
    assert p.returncode == 0, f"not installed here: {p.stdout}{p.stderr}"


def test_the_licence_is_the_one_package_xml_names():
    p = _package()
    assert [str(x) for x in p.licenses] == ["Apache-2.0"]
    text = (REPO / "LICENSE").read_text()
    assert "Apache License" in text and "Version 2.0, January 2004" in text
