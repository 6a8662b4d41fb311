<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ros_runtime</name>
  <version>0.1.0</version>
  <description>The ROS 2 client layer of the nodes: rclpy, or a CycloneDDS backend byte-compatible with ROS 2 Jazzy; message classes, CDR codec, RIHS01 type hashes</description>
  <maintainer email="maintainers@users.noreply.nutshell.example">Nutshell maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>python3-setuptools</buildtool_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- pip only (no rosdep key; pip install from the repository's pyproject.toml): cyclonedds -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
