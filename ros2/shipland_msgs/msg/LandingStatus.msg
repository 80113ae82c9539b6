# shipland::msg::LandingStatus as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
StepStamp stamp
float64[4] e1
float64[4] e2
bool within_touchdown_band
uint8 flight_mode
uint8 landing_phase
uint64 vessel_seq
uint64 estimate_seq
float64[4] dhat
bool forecast_valid
float64 forecast_horizon_s
float64 forecast_heave_m
float64 forecast_heave_rate_mps
float64 forecast_deck_roll_rad
float64 forecast_deck_pitch_rad
bool deck_estimated
float64[7] deck_estimate
float64[7] deck_estimate_sd
float64[2] horizontal_dhat
