// The vessel role's stream, opened as the scenario's vessel.source says: nothing for the model,
// a recorded stream (a shipland recording, an MCAP file, a CSV motion log: VesselReplay) or a
// live ROS 2 topic (LiveVessel). Every source is opened and validated here, before anything is
// published, and what it is is logged.
#pragma once

#include <memory>

#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/sim/role.hpp"
#include "shipland/vessels/vessel_replay.hpp"

namespace shipland::vessels {

// Logs what a replay is (its samples and span, how it is played, whether as measured data, and
// what its reader derived or adjusted), for the process and `shipland sim` alike.
void SayReplay(const config::VesselSourceConfig& source, const VesselReplay& replay);

// The stream for source, or null for the model. A live topic is subscribed on participant and
// has its first valid sample in within startup_timeout_s. Throws config::ConfigError for a live
// topic in lockstep (it has no steps), vessels::StreamError for a stream that does not load,
// std::runtime_error where no valid live sample came in time (saying what was refused).
std::unique_ptr<sim::VesselStream> OpenVesselSource(const config::VesselSourceConfig& source,
                                                    bool lockstep, dds::Participant* participant,
                                                    double startup_timeout_s);

}  // namespace shipland::vessels
