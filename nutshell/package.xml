<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>nutshell</name>
  <version>0.1.0</version>
  <description>The nutshell CLI, launch system, scenarios and launch files, experiments and benchmarks of the pipeline</description>
  <maintainer email="maintainers@users.noreply.nutshell.example">Nutshell maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>python3-setuptools</buildtool_depend>

  <exec_depend>robot_model</exec_depend>
  <exec_depend>trajectory_node</exec_depend>
  <exec_depend>controller_node</exec_depend>
  <exec_depend>ik_node</exec_depend>
  <exec_depend>sim_node</exec_depend>
  <exec_depend>bags</exec_depend>
  <exec_depend>ros_runtime</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ros2launch</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- pip only (no rosdep key; pip install from the repository's pyproject.toml): cyclonedds -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
