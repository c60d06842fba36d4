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
"""ament_python package: `colcon build` installs the node executables under
lib/rmfc_ros (where `ros2 run rmfc_ros <node>` looks) and config/ under share/rmfc_ros."""
import os
import runpy
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup

# the node registry names every node's console script once (standard library only)
NODES = runpy.run_path("rmfc_ros/stack/nodes.py")
# what the nodes need, and the experiment tools' extra (standard library only)
DEPS = runpy.run_path("rmfc_ros/stack/dependencies.py")

package_name = "rmfc_ros"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(include=["rmfc_ros", "rmfc_ros.*", "sim_node"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml", "LICENSE"]),
        ("share/" + package_name + "/launch", glob("launch/*.launch.py")),
        ("share/" + package_name + "/rosdep", glob("rosdep/*.yaml")),
        # every file of config/, each directory as it is (gains/<vehicle dirs>/, published/<vehicle>/)
        *((f"share/{package_name}/{d}", sorted(str(Path(d) / f) for f in files))
          for d, _, files in sorted(os.walk("config")) if files),
    ],
    install_requires=["setuptools", *DEPS["pip_names"](DEPS["CORE"])],
    extras_require={"experiments": DEPS["pip_names"](DEPS["EXPERIMENTS"]), "test": ["pytest", "rosbags"]},
    zip_safe=True,
    maintainer="rmfc_ros maintainers",
    maintainer_email="rmfc-ros@users.noreply.github.com",
    description="R-MFC quadrotor control (Bouzid et al., CCTA 2017) on ROS 2 Jazzy",
    license="Apache-2.0",
    entry_points={
        "console_scripts": ["rmfc = rmfc_ros.cli:main", *NODES["console_scripts"]()],
    },
)
