# shipland::msg::DisturbanceEstimate as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64[4] dhat
float64[4] z
float64[4] next_base
float64[4] next_gain
uint64 next_command_seq
