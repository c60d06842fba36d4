<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rmfc_ros</name>
  <version>0.1.0</version>
  <description>Revisited model-free control (R-MFC) of a quadrotor with on-line disturbance
    compensation (Bouzid, Siguerdidjane and Bestaoui, CCTA 2017), with backstepping, MFC,
    SE(3), integral backstepping and INDI baselines, the paper's five scenarios and Table 3
    metrics, as ROS 2 nodes, launch files and a batched core.</description>
  <maintainer email="rmfc-ros@users.noreply.github.com">rmfc_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS 2 packages -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- Python packages (rmfc_ros/stack/dependencies.py): rosdistro keys, and rosdep/rmfc_ros.yaml's
       (-pip) for those it lacks; the experiment tools' (rmfc table, tune, sweep, plot) only with
       RMFC_EXPERIMENTS=1, as pip's rmfc_ros[experiments] -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-mcap-ros2-support-pip</exec_depend>
  <exec_depend>python3-zstandard-pip</exec_depend>
  <exec_depend condition="$RMFC_EXPERIMENTS == 1">python3-matplotlib</exec_depend>
  <exec_depend condition="$RMFC_EXPERIMENTS == 1">python3-tqdm</exec_depend>
  <exec_depend condition="$RMFC_EXPERIMENTS == 1">python3-deap-pip</exec_depend>
  <exec_depend condition="$RMFC_EXPERIMENTS == 1">python3-dask-distributed-pip</exec_depend>
  <exec_depend condition="$RMFC_EXPERIMENTS == 1">python3-pyarrow-pip</exec_depend>
  <exec_depend condition="$RMFC_EXPERIMENTS == 1">python3-rotorpy-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>
  <test_depend>python3-psutil</test_depend>
  <test_depend>ament_copyright</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>ros2launch</test_depend>
  <test_depend>ros2lifecycle</test_depend>
  <test_depend>ros2param</test_depend>
  <test_depend>ros2run</test_depend>
  <test_depend>ros2topic</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
