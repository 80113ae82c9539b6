// vessel_motion's command-line replay options (--replay FILE ...), over the scenario's
// vessel.source.
#include "shipland/components/bindings.hpp"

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

config::VesselSourceConfig WithReplayOverrides(config::VesselSourceConfig src,
                                               const ReplayOverrides& o) {
  if (!o.file.empty()) {
    // A replay the scenario does not name is taken as the deck itself (noise clean): the air
    // side reads the scenario, not this command line, so its deck estimator is on only for a
    // measured replay the scenario declares (vessel.source, docs/recording.md).
    if (src.kind != config::VesselSourceConfig::Kind::kReplay) src.noise = "clean";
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

}  // namespace shipland::components
