# shipland::msg::VesselTruth as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64[3] d_tf_n
float64 d_t4_nm
float64[7] sensor_error
