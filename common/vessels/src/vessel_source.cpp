#include "shipland/vessels/vessel_source.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "shipland/vessels/live_vessel.hpp"
#include "shipland/vessels/vessel_replay.hpp"

namespace shipland::vessels {

namespace {

std::unique_ptr<sim::VesselStream> OpenReplay(const config::VesselSourceConfig& src) {
  auto replay = std::make_unique<VesselReplay>(OpenVesselReplay(src));
  SayReplay(src, *replay);
  return replay;
}

std::unique_ptr<sim::VesselStream> OpenLive(const config::VesselSourceConfig& src,
                                            dds::Participant* participant, double wait_s) {
  if (participant == nullptr) {
    throw std::logic_error("vessel.source kind ros2_topic needs a DDS participant");
  }
  auto live = std::make_unique<LiveVessel>(*participant, src);
  spdlog::info(
      "live from ROS 2 topic {} ({}, nav_msgs::msg::dds_::Odometry_): waiting up to {} s "
      "for its first sample",
      src.topic, live->wire_topic(), wait_s);
  if (!live->WaitForFirst(wait_s)) {
    const std::string refused = live->last_refusal();
    throw std::runtime_error(fmt::format(
        "no valid nav_msgs/msg/Odometry on {} ({}) within {} s (timing.startup_timeout_s){}",
        src.topic, live->wire_topic(), wait_s,
        refused.empty() ? ""
                        : fmt::format("; {} refused, the last: {}", live->refused(), refused)));
  }
  return live;
}

}  // namespace

void SayReplay(const config::VesselSourceConfig& src, const VesselReplay& replay) {
  const auto& st = replay.player.stream();
  spdlog::info(
      "replaying {}: {} samples, stream time {} to {} s, from {} s at rate {}, {} "
      "interpolation, at the end: {}",
      src.file, st.samples.size(), st.start_s(), st.end_s(), src.start_s, src.rate,
      src.interpolation, src.end);
  if (replay.deck_truth) {
    spdlog::info(
        "{}: measured data (vessel.source.noise): the air side receives the samples as "
        "recorded, {} s late; the plant's deck is the log smoothed at {} Hz without phase",
        src.file, replay.latency_s, src.smoothing_hz);
  } else if (replay.truth.empty() && replay.sensor_error.empty()) {
    spdlog::info("{}: declared clean (vessel.source.noise): the log is the deck", src.file);
  }
  for (const auto& n : st.notes) spdlog::info("{}: {}", src.file, n);
}

std::unique_ptr<sim::VesselStream> OpenVesselSource(const config::VesselSourceConfig& source,
                                                    bool lockstep, dds::Participant* participant,
                                                    double startup_timeout_s) {
  using Kind = config::VesselSourceConfig::Kind;
  switch (source.kind) {
    case Kind::kReplay:
      return OpenReplay(source);
    case Kind::kRos2Topic:
      if (lockstep) {
        throw config::ConfigError(
            "vessel.source kind ros2_topic is live: it runs in realtime only (the run is in "
            "lockstep)");
      }
      return OpenLive(source, participant, startup_timeout_s);
    case Kind::kSim:
      break;
  }
  return nullptr;
}

}  // namespace shipland::vessels
