# shipland::msg::Touchdown as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
int64 publish_system_ns
uint64 seq
float64 sim_time_s
float64 sink_speed_mps
float64 miss_distance_m
float64 deck_roll_rad
float64 deck_pitch_rad
float64 deck_heave_rate_mps
float64 roll_rad
float64 pitch_rad
bool within_limits
string<=96 outside
