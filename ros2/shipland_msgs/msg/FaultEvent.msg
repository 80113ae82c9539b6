# shipland::msg::FaultEvent as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
int64 publish_system_ns
uint32 index
string<=16 kind
string<=32 target
string<=48 topic
string<=48 field
float64 at_s
float64 duration_s
float64 run_time_s
string<=160 detail
