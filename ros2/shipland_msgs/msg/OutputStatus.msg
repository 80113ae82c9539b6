# shipland::msg::OutputStatus as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
string<=48 topic
uint64 published
int64 last_seq
