<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>bags</name>
  <version>0.1.0</version>
  <description>Crash-safe rosbag2 MCAP writer and recorder (bag_recorder), reader, recover, info, export, analysis and plots</description>
  <maintainer email="maintainers@users.noreply.nutshell.example">Nutshell maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>python3-setuptools</buildtool_depend>

  <exec_depend>ros_runtime</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- pip only (no rosdep key; pip install from the repository's pyproject.toml): zstandard, lz4 -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
