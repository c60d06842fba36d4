# rosdep keys of the Python packages rmfc_ros needs that the rosdistro index (rosdep/python.yaml)
# has no key for: each installs with pip. Use it without editing system files: from a workspace
# holding src/rmfc_ros (README, "The ROS 2 route"),
#   mkdir -p rosdep && echo "yaml file://$PWD/src/rmfc_ros/rosdep/rmfc_ros.yaml" > rosdep/50-rmfc_ros.list
#   export ROSDEP_SOURCE_PATH=$PWD/rosdep:/etc/ros/rosdep/sources.list.d && rosdep update
# The versions this project is tested with are requirements.txt's.
python3-mcap-pip:
  debian:
    pip:
      packages: [mcap]
  ubuntu:
    pip:
      packages: [mcap]
python3-mcap-ros2-support-pip:
  debian:
    pip:
      packages: [mcap-ros2-support]
  ubuntu:
    pip:
      packages: [mcap-ros2-support]
python3-deap-pip:
  debian:
    pip:
      packages: [deap]
  ubuntu:
    pip:
      packages: [deap]
python3-dask-distributed-pip:
  debian:
    pip:
      packages: [dask, distributed]
  ubuntu:
    pip:
      packages: [dask, distributed]
python3-pyarrow-pip:
  debian:
    pip:
      packages: [pyarrow]
  ubuntu:
    pip:
      packages: [pyarrow]
python3-rotorpy-pip:
  debian:
    pip:
      packages: [rotorpy]
  ubuntu:
    pip:
      packages: [rotorpy]
python3-rosbags-pip:
  debian:
    pip:
      packages: [rosbags]
  ubuntu:
    pip:
      packages: [rosbags]
python3-zstandard-pip:
  debian:
    pip:
      packages: [zstandard]
  ubuntu:
    pip:
      packages: [zstandard]
