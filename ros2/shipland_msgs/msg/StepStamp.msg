# shipland::msg::StepStamp as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
uint64 seq
float64 sim_time_s
int64 publish_system_ns
int64 publish_steady_ns
uint16 instance
