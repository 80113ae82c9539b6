# shipland::msg::ComponentStatus as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units
# and frames are in its comments) in the same order, so the same CDR bytes.
# Written by tools/ros2_msgs.py.
# ComponentState (the uint32 field of that type)
uint32 COMPONENT_STATE_STARTING=0
uint32 COMPONENT_STATE_RUNNING=1
uint32 COMPONENT_STATE_DEGRADED=2
uint32 COMPONENT_STATE_STOPPED=3
string<=32 component_name
uint16 instance
string<=64 host
int32 pid
uint32 state
int64 publish_system_ns
uint64 samples_published
uint32 offered_deadline_missed
float64 cpu_time_s
bool clocks_synchronised
InputStatus[<=8] inputs
string<=16 scenario_digest
Figure[<=12] figures
OutputStatus[<=4] outputs
