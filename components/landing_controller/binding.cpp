// landing_controller (air side): the controller role bound to DDS. From QuadrotorState,
// VesselState and DisturbanceEstimate it publishes ControlCommand (U0, U, which inputs
// saturated, F_total and M) and LandingStatus. Every decision (the ladder, when to answer
// without an estimate, what is not sent, when a status is due) is the role's
// (sim/controller_role.hpp).
#include "shipland/components/bindings.hpp"
#include "shipland/sim/controller_role.hpp"

namespace shipland::components {

int BindLandingController(Component& c) {
  namespace topics = dds::topics;
  sim::ControllerRole role(c.scenario());
  c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  c.In<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  c.Out<msg::ControlCommandPubSubType>(topics::kControlCommand);
  c.Out<msg::LandingStatusPubSubType>(topics::kLandingStatus);
  return c.Run(role);
}

}  // namespace shipland::components
