# shipland::msg::QuadrotorState as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64[3] p_e_m
float64[3] eta_rad
float64[3] v_b_mps
float64[3] omega_b_radps
uint64 command_seq
bool autopilot_hold
bool on_deck
float64[3] truth_d_f_n
float64[3] truth_d_m_nm
