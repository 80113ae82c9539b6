# shipland::msg::QuadrotorTruth as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64[3] d_f_n
float64[3] d_m_nm
