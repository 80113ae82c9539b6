# shipland::msg::ControlCommand as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64[4] u0
float64[4] u
bool[4] saturated
float64 f_total_n
float64[3] m_b_nm
int64 state_publish_steady_ns
