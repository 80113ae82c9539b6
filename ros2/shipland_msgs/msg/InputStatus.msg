# shipland::msg::InputStatus as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
string<=48 topic
bool heard
uint64 received
uint64 last_seq
uint32 deadline_missed
uint32 samples_lost
uint32 liveliness_changes
uint32[72] latency_hist
float64 latency_max_us
bool latency_cross_host
uint64 used
uint32[72] age_hist
float64 age_max_us
bool age_cross_host
uint32[7] refused
string<=120 last_refusal
int16 source_instance
uint32 failovers
int64 last_failover_seq
int64 last_failover_from_seq
