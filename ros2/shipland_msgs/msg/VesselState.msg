# shipland::msg::VesselState as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64 x2_m
float64 y2_m
float64 z2_m
float64 psi2_rad
float64 u2_mps
float64 v2_mps
float64 w2_mps
float64 r2_radps
float64 heave_acc_mps2
float64 yaw_acc_radps2
float64 deck_roll_rad
float64 deck_pitch_rad
float64 deck_roll_rate_radps
float64 deck_pitch_rate_radps
float64[3] truth_d_tf_n
float64 truth_d_t4_nm
float64[7] truth_sensor_error
