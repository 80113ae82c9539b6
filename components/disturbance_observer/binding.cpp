// disturbance_observer (air side): the observer role bound to DDS. From QuadrotorState,
// VesselState and the unsaturated command U0 held over the last step, it publishes the
// estimate of the lumped disturbance D (13) as DisturbanceEstimate; in realtime on each
// ControlCommand, with the state it answers (sim/observer_role.hpp).
#include "shipland/components/bindings.hpp"
#include "shipland/sim/observer_role.hpp"

namespace shipland::components {

int BindDisturbanceObserver(Component& c) {
  namespace topics = dds::topics;
  sim::ObserverRole role(c.scenario());
  c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);
  c.Out<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  return c.Run(role);
}

}  // namespace shipland::components
