# shipland::msg::RoleState as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
string<=32 component_name
uint16 instance
string<=32 version
string<=16 scenario_digest
uint64 seq
float64 sim_time_s
int64 saved_steady_ns
uint32 digest
uint8[<=262144] state
