// quadrotor_plant (air side, stands in for the vehicle): the plant role bound to DDS. It
// publishes QuadrotorState (with its simulation truth) for every step and integrates the
// ControlCommand it holds over each control period; in realtime the role's command watch decides
// when the vehicle's own hold flies instead (sim/plant_role.hpp). With quadrotor.gear its gear
// meets the deck of the newest VesselState and its touchdown is published once.
#include "shipland/components/bindings.hpp"
#include "shipland/sim/plant_role.hpp"

namespace shipland::components {

int BindQuadrotorPlant(Component& c) {
  namespace topics = dds::topics;
  sim::QuadrotorPlantRole role(c.scenario());
  c.Out<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);
  c.InWhereRead<msg::VesselStatePubSubType>(topics::kVesselState);
  if (c.scenario().gear.on) {
    c.EventOut<msg::TouchdownPubSubType>(topics::kTouchdown, topics::kTouchdownWriterProfile);
  }
  return c.Run(role);
}

}  // namespace shipland::components
