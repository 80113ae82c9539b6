# A ROS 2 interface package (colcon build in a ROS 2 workspace; not part of shipland's own
# build): the messages of msg/, written from idl/ShiplandTypes.idl by tools/ros2_msgs.py.
cmake_minimum_required(VERSION 3.8)
project(shipland_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/StepStamp.msg
  msg/VesselState.msg
  msg/VesselTruth.msg
  msg/QuadrotorState.msg
  msg/QuadrotorTruth.msg
  msg/DisturbanceEstimate.msg
  msg/ControlCommand.msg
  msg/LandingStatus.msg
  msg/Touchdown.msg
  msg/InputStatus.msg
  msg/Figure.msg
  msg/FaultEvent.msg
  msg/OutputStatus.msg
  msg/ComponentStatus.msg
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
