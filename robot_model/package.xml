<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>robot_model</name>
  <version>0.1.0</version>
  <description>URDF/DH to Pinocchio robot model: forward kinematics, Jacobians, dynamics (M, c, C, g, RNEA, ABA), rotations, DH to URDF export and the lecture's robots</description>
  <maintainer email="maintainers@users.noreply.nutshell.example">Nutshell maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>python3-setuptools</buildtool_depend>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>pinocchio</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
