// vessel_motion (ship side): the vessel role bound to DDS. It publishes VesselState, from the
// vessel model (5)-(6) with its Section IV disturbances or from a recorded or live stream
// (vessels/vessel_source.hpp): nothing downstream can tell them apart except through the
// data. Each VesselState also carries, as simulation truth, the disturbance terms behind the
// motion (zero for a CSV log).
#include "shipland/components/bindings.hpp"
#include "shipland/sim/vessel_role.hpp"
#include "shipland/vessels/vessel_source.hpp"

namespace shipland::components {

int BindVesselMotion(Component& c, const ReplayOverrides& overrides) {
  const auto stream = vessels::OpenVesselSource(
      WithReplayOverrides(c.config().vessel_source, overrides), c.lockstep(),
      c.transport().participant(), c.config().timing.startup_timeout_s);
  sim::VesselMotionRole role(c.scenario(), stream.get());
  c.Out<msg::VesselStatePubSubType>(dds::topics::kVesselState);
  c.InWhereRead<msg::ControlCommandPubSubType>(dds::topics::kControlCommand);  // its clock
  return c.Run(role);
}

}  // namespace shipland::components
