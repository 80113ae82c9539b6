<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>shipland_msgs</name>
  <version>0.1.0</version>
  <description>shipland's samples as ROS 2 messages (the layout of idl/ShiplandTypes.idl), so that ROS 2 tools see a shipland run with shipland's launch --ros2-names.</description>
  <maintainer email="shipland@example.org">shipland developers</maintainer>
  <license>LicenseRef-shipland</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
