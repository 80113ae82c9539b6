// The ship side's motion from a recorded stream: a shipland recording (its VesselState and
// VesselTruth samples) or a CSV motion log (see shipland/vessels/motion_stream.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/config/scenario_config.hpp"
#include "shipland/core/vessel.hpp"
#include "shipland/mcap/mcap.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/vessels/motion_stream.hpp"

namespace shipland::vessels {

// A motion sample as the vessel role's sample (no truth: zero disturbance, no sensor error).
sim::VesselSample VesselSampleOf(const vessels::MotionSample& m);

// An odometry (nav_msgs/msg/Odometry's pose and body twist, ENU world and FLU body) as a
// motion sample (t_s left 0): docs/recording.md, "Frames". Throws vessels::StreamError naming
// where for an orientation that is not a unit quaternion.
struct OdometryFields {
  double position[3] = {0, 0, 0}, orientation[4] = {0, 0, 0, 1};  // orientation x, y, z, w
  double linear[3] = {0, 0, 0}, angular[3] = {0, 0, 0};           // in the body frame
};
vessels::MotionSample MotionOfOdometry(const OdometryFields& o, const std::string& where);

// A VesselState as a motion sample (t_s its sim_time_s).
vessels::MotionSample MotionOf(const msg::VesselState& v);
// The VesselState stream of a recording, in step order.
vessels::MotionStream LoadRecordedVesselStream(const std::string& recording);

// As a stream for the vessel role (sim::VesselStream): the motion at a run time.
struct VesselReplay final : sim::VesselStream {
  VesselReplay(vessels::MotionPlayer p,
               std::vector<std::pair<double, core::VesselDisturbanceTerms>> t, double start,
               double r, std::string f)
      : player(std::move(p)), truth(std::move(t)), start_s(start), rate(r), file(std::move(f)) {}

  vessels::MotionPlayer player;
  // The disturbance terms the recorded vessel applied, by stream time: a recording has them;
  // a CSV log has none, and its motion is taken whole (the vessel part of d is zero).
  std::vector<std::pair<double, core::VesselDisturbanceTerms>> truth;
  // What the recorded run's deck sensor got wrong, by stream time (vessel.sensor): the
  // replayed samples are what its air side received, and this keeps their truth.
  std::vector<std::pair<double, core::DeckSensorError>> sensor_error;
  // vessel.source.noise measured (a log with no truth of its own): the plant's deck, the log
  // smoothed (vessels::Smoothed), and how late the air side receives each sample; the player
  // then gives the samples as they were, held.
  std::optional<vessels::MotionPlayer> deck_truth;
  double latency_s = 0.0;
  double start_s = 0.0;  // stream time at run time 0
  double rate = 1.0;     // stream seconds per run second (realtime); 0: unpaced
  std::string file;      // where the stream came from, for messages

  // Stream time for a run time: t_stream = start + t_run * rate (rate 0 counts as 1).
  double StreamTime(double t_run_s) const;
  // The recorded disturbance at stream time t (the sample at or before it), or zero.
  core::VesselDisturbanceTerms TruthAt(double t_stream_s) const;

  std::optional<sim::VesselSample> At(double t_run_s) const override;
  // deck_truth: the sample at stream time ts as the air side receives it, its error the
  // difference from the smoothed log.
  std::optional<sim::VesselSample> Measured(double ts) const;
  std::string Gap(double t_run_s) const override;
  bool paced() const override { return rate > 0.0; }
};

// The motion stream of one topic of an MCAP file: nav_msgs/msg/Odometry of a ROS 2 bag (time
// from header.stamp, from the first message on; heave and yaw accelerations by central
// differences) or shipland's own export (shipland::msg::VesselState, with the truth it
// carried). topic empty: the file's only topic of those types. Throws vessels::StreamError
// naming the file, the topic and what is wrong (not MCAP, cut short, a topic of another type:
// the file's topics and types listed; a message that does not decode, time going back).
struct McapVessel {
  vessels::MotionStream stream;
  std::string topic, type;
  std::vector<std::pair<double, core::VesselDisturbanceTerms>> truth;
  std::vector<std::pair<double, core::DeckSensorError>> sensor_error;
};
McapVessel LoadMcapVessel(const std::string& file, const std::string& topic);
// The same of a file already read (mcap::ReadBytes: the fuzz target).
McapVessel McapVesselOf(const mcap::ReadResult& r, const std::string& file,
                        const std::string& topic);

// Opens the replay a scenario's vessel.source names (by extension: .sqlite or .db is a
// recording, .mcap an MCAP file (vessel.source.topic), anything else a CSV log). Throws
// vessels::StreamError or RecordingError.
VesselReplay OpenVesselReplay(const config::VesselSourceConfig& source);

}  // namespace shipland::vessels
