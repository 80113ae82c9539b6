// vessel_motion (ship side): the vessel role bound to DDS. It publishes VesselState, from the
// vessel model (5)-(6) with its Section IV disturbances or from a recorded stream (a shipland
// recording or a CSV motion log): nothing downstream can tell the two apart except through the
// data. Each VesselState also carries, as simulation truth, the disturbance terms behind the
// motion (zero for a CSV log).
#include <spdlog/spdlog.h>

#include <optional>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/recording/live_vessel.hpp"
#include "shipland/recording/vessel_replay.hpp"
#include "shipland/sim/roles.hpp"

namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace components = shipland::components;
namespace config = shipland::config;
namespace recording = shipland::recording;
namespace topics = shipland::dds::topics;

namespace shipland::components {

void AddReplayOptions(CLI::App& app, ReplayOverrides& o) {
  app.add_option("--replay", o.file,
                 "replay this shipland recording (.sqlite), MCAP file (a ROS 2 bag's "
                 "nav_msgs/msg/Odometry, shipland's export) or CSV motion log instead of the model")
      ->check(CLI::ExistingFile);
  app.add_option("--replay-topic", o.topic,
                 "MCAP replay: the topic (default: the file's only Odometry or VesselState topic)");
  app.add_option("--rate", o.rate,
                 "realtime replay: stream seconds per run second (0.5, 2, ...; 0 = unpaced)")
      ->check(CLI::Range(0.0, 1.0e9));
  app.add_option("--start", o.start_s, "stream time at run time 0 (s)")
      ->check(CLI::Range(-1.0e9, 1.0e9));
  app.add_option("--end", o.end_s, "stream time where the stream ends (s)")
      ->check(CLI::Range(-1.0e9, 1.0e9));
  app.add_option("--interpolation", o.interpolation, "between samples")
      ->check(CLI::IsMember({"linear", "hermite"}));
  app.add_option("--at-end", o.end, "past the end of the stream")
      ->check(CLI::IsMember({"stop", "hold", "loop"}));
}

namespace {

config::VesselSourceConfig SourceOf(const components::Component& c, const ReplayOverrides& o) {
  config::VesselSourceConfig src = c.config().vessel_source;
  if (!o.file.empty()) {
    src.kind = config::VesselSourceConfig::Kind::kReplay;
    src.file = o.file;
  }
  if (o.rate) src.rate = *o.rate;
  if (o.start_s) src.start_s = *o.start_s;
  if (o.end_s) src.end_s = *o.end_s;
  if (!o.interpolation.empty()) src.interpolation = o.interpolation;
  if (!o.end.empty()) src.end = o.end;
  if (!o.topic.empty()) src.topic = o.topic;
  return src;
}

// The live ROS 2 source, subscribed and with its first sample in; nullptr (logged) when it
// cannot be: in lockstep (a live topic has no steps), or no valid sample within the startup time.
std::unique_ptr<recording::LiveVessel> OpenLive(Component& c,
                                                const config::VesselSourceConfig& src) {
  if (c.lockstep()) {
    spdlog::error(
        "vessel.source kind ros2_topic is live: it runs in realtime only (the run is "
        "in lockstep)");
    return nullptr;
  }
  auto live = std::make_unique<recording::LiveVessel>(*c.transport().participant(), src);
  const double wait_s = c.config().timing.startup_timeout_s;
  spdlog::info(
      "live from ROS 2 topic {} ({}, nav_msgs::msg::dds_::Odometry_): waiting up to {} s "
      "for its first sample",
      src.topic, live->wire_topic(), wait_s);
  if (!live->WaitForFirst(wait_s)) {
    const std::string refused = live->last_refusal();
    spdlog::error(
        "no valid nav_msgs/msg/Odometry on {} ({}) within {} s (timing.startup_timeout_s){}",
        src.topic, live->wire_topic(), wait_s,
        refused.empty() ? "" : fmt::format("; {} refused, the last: {}", live->refused(), refused));
    return nullptr;
  }
  return live;
}

}  // namespace

int BindVesselMotion(Component& c, const ReplayOverrides& overrides) {
  const config::VesselSourceConfig src = SourceOf(c, overrides);
  // Open and validate the stream before anything is published.
  std::optional<recording::VesselReplay> replay;
  if (src.kind == config::VesselSourceConfig::Kind::kReplay) {
    replay.emplace(recording::OpenVesselReplay(src));
    const auto& st = replay->player.stream();
    spdlog::info(
        "replaying {}: {} samples, stream time {} to {} s, from {} s at rate {}, {} "
        "interpolation, at the end: {}",
        src.file, st.samples.size(), st.start_s(), st.end_s(), src.start_s, src.rate,
        src.interpolation, src.end);
    for (const auto& n : st.notes) spdlog::info("{}: {}", src.file, n);
  }
  std::unique_ptr<recording::LiveVessel> live;
  if (src.kind == config::VesselSourceConfig::Kind::kRos2Topic) {
    live = OpenLive(c, src);
    if (!live) return c.lockstep() ? 2 : 1;
  }
  const sim::VesselStream* stream =
      replay ? static_cast<const sim::VesselStream*>(&*replay) : live.get();
  sim::VesselMotionRole vessel(c.scenario(), stream);

  auto& state_out = c.Out<msg::VesselStatePubSubType>(topics::kVesselState);
  if (c.lockstep()) c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);  // its clock
  if (!c.Start()) return 1;

  auto send = [&](const sim::VesselSample& v) {
    msg::VesselState m = sdds::StateMsgOf(v);  // with the simulation truth
    state_out.Publish(m);
  };
  // Publishes step k; false if a replayed stream has nothing for it.
  auto publish = [&](std::int64_t k) {
    const auto v = vessel.Output(k);
    if (!v) {
      spdlog::error("{}", vessel.NoOutput(k));
      return false;
    }
    send(*v);
    return true;
  };

  spdlog::info("{} mode, {} steps of {} s, vessel from {}", c.mode(), c.steps(),
               c.scenario().sim.control_dt_s,
               replay ? "a recorded stream"
               : live ? "a live ROS 2 topic"
                      : "the model");
  bool ok = false;
  if (c.lockstep()) {
    // The command of the step before paces the vessel.
    ok = c.RunLockstep(vessel, [&](std::int64_t, const sim::StepSamples& out) {
      send(*out.vessel);
      return true;
    });
  } else {
    // After a stall the deck has moved on: the steps past are advanced without publishing.
    ok = c.RunPaced(
        [&](std::int64_t n) {
          if (!publish(n)) return false;
          if (n < c.steps()) vessel.Advance(n);
          return true;
        },
        !replay || src.rate > 0.0,
        [&](std::int64_t n) {
          vessel.Advance(n);
          return true;
        });
  }
  return c.End(ok);
}

}  // namespace shipland::components
