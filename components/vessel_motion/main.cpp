// vessel_motion (ship side): publishes VesselState, from the vessel model (5)-(6) with its
// Section IV disturbances, or from a recorded stream (a shipland recording or a CSV motion
// log). Nothing downstream can tell the two apart except through the data. It also publishes,
// as simulation truth, the disturbance terms behind the motion (zero for a CSV log).
#include <spdlog/spdlog.h>

#include <optional>

#include "shipland/components/component.hpp"
#include "shipland/components/loop.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/recording/vessel_replay.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace components = shipland::components;
namespace config = shipland::config;
namespace recording = shipland::recording;
namespace topics = shipland::dds::topics;

namespace {

// Command-line overrides of the scenario's vessel.source.
struct ReplayOverrides {
  std::string file;
  std::optional<double> rate, start_s, end_s;
  std::string interpolation, end;
};
ReplayOverrides g_overrides;

void AddReplayOptions(CLI::App& app) {
  app.add_option("--replay", g_overrides.file,
                 "replay this shipland recording (.sqlite) or CSV motion log instead of the model")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", g_overrides.rate,
                 "realtime replay: stream seconds per run second (0.5, 2, ...; 0 = unpaced)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--start", g_overrides.start_s, "stream time at run time 0 (s)");
  app.add_option("--end", g_overrides.end_s, "stream time where the stream ends (s)");
  app.add_option("--interpolation", g_overrides.interpolation, "between samples")
      ->check(CLI::IsMember({"linear", "hermite"}));
  app.add_option("--at-end", g_overrides.end, "past the end of the stream")
      ->check(CLI::IsMember({"stop", "hold", "loop"}));
}

config::VesselSourceConfig SourceOf(const components::Component& c) {
  config::VesselSourceConfig src = c.config().vessel_source;
  const ReplayOverrides& o = g_overrides;
  if (!o.file.empty()) {
    src.kind = config::VesselSourceConfig::Kind::kReplay;
    src.file = o.file;
  }
  if (o.rate) src.rate = *o.rate;
  if (o.start_s) src.start_s = *o.start_s;
  if (o.end_s) src.end_s = *o.end_s;
  if (!o.interpolation.empty()) src.interpolation = o.interpolation;
  if (!o.end.empty()) src.end = o.end;
  return src;
}

int Run(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  const config::VesselSourceConfig src = SourceOf(c);
  const bool replaying = src.kind == config::VesselSourceConfig::Kind::kReplay;
  // Open and validate the stream before anything is published.
  std::optional<recording::VesselReplay> replay;
  if (replaying) {
    replay.emplace(recording::OpenVesselReplay(src));
    const auto& st = replay->player.stream();
    spdlog::info(
        "replaying {}: {} samples, stream time {} to {} s, from {} s at rate {}, {} "
        "interpolation, at the end: {}",
        src.file, st.samples.size(), st.start_s(), st.end_s(), src.start_s, src.rate,
        src.interpolation, src.end);
    for (const auto& n : st.notes) spdlog::info("{}: {}", src.file, n);
  }

  auto& state_out = c.Output<msg::VesselStatePubSubType>(topics::kVesselState, 2);
  auto& truth_out = c.Output<msg::VesselTruthPubSubType>(topics::kVesselTruth, 0);
  auto* command =
      c.lockstep() ? &c.Input<msg::ControlCommandPubSubType>(topics::kControlCommand) : nullptr;
  if (!c.Start()) return 1;

  core::VesselPlant vessel(s.vessel, s.vessel_disturbance);
  vessel.Reset(s.vessel_initial);
  const std::int64_t steps = s.ControlSteps();
  const int sub = s.PlantStepsPerControlStep();
  const double dt_plant = s.sim.plant_dt_s, dt_control = s.sim.control_dt_s;

  // Publishes step k; false if a replayed stream has nothing for it.
  auto publish = [&](std::int64_t k) {
    const double t = static_cast<double>(k) * dt_control;
    msg::VesselState m;
    msg::VesselTruth truth;
    if (replaying) {
      const double ts = replay->StreamTime(t);
      const auto sample = replay->player.At(ts);
      if (!sample) {
        spdlog::error(
            "{}: the stream has no sample for run time {} s (stream time {} s; it "
            "covers {} to {} s and vessel.source.end is stop)",
            src.file, t, ts, replay->player.stream().start_s(), replay->player.stream().end_s());
        return false;
      }
      core::VesselState v;
      v.x2_m = sample->x2_m;
      v.y2_m = sample->y2_m;
      v.z2_m = sample->z2_m;
      v.psi2_rad = sample->psi2_rad;
      v.u2_mps = sample->u2_mps;
      v.v2_mps = sample->v2_mps;
      v.w2_mps = sample->w2_mps;
      v.r2_radps = sample->r2_radps;
      m = sdds::ToMsg(v, core::KinematicsOf(v, {sample->heave_acc_mps2, sample->yaw_acc_radps2}));
      truth = sdds::ToMsg(replay->TruthAt(ts));
    } else {
      m = sdds::ToMsg(vessel.state(), vessel.Kinematics());
      truth = sdds::ToMsg(vessel.DisturbanceAt(t));
    }
    sdds::StampNow(m.stamp(), static_cast<std::uint64_t>(k), t);
    state_out.Publish(m);
    truth.stamp(m.stamp());
    truth_out.Publish(truth);
    return true;
  };
  auto advance = [&](std::int64_t k) {
    if (replaying) return;
    for (int j = 0; j < sub; ++j) {
      vessel.Step(static_cast<double>(k * sub + j) * dt_plant, dt_plant);
    }
  };

  spdlog::info("{} mode, {} steps of {} s, vessel from {}", c.mode(), steps, dt_control,
               replaying ? "a recorded stream" : "the model");
  if (c.lockstep()) {
    if (!publish(0)) return 1;
    for (std::int64_t k = 0; k < steps; ++k) {
      // Step k -> k+1 only once the command of step k exists (lockstep).
      if (!c.WaitUntil([&] { return components::LatestSeq(*command) >= k; },
                       "ControlCommand " + std::to_string(k))) {
        return 1;
      }
      command->MarkUsed(*command->mailbox().Latest());  // the command paces the vessel
      advance(k);
      if (!publish(k + 1)) return 1;
    }
  } else {
    const bool paced = !replaying || src.rate > 0.0;
    components::Pacer pacer(dt_control);
    for (std::int64_t k = 0; k <= steps && !components::Component::StopRequested(); ++k) {
      if (paced) pacer.Wait();
      if (!publish(k)) return 1;
      if (k < steps) advance(k);
    }
  }
  c.Finish();
  spdlog::info("done at t = {} s", static_cast<double>(steps) * dt_control);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return components::RunComponent(
      argc, argv, "vessel_motion",
      "Ship side: the vessel's motion, from its 4-DOF model (5)-(6) or a recorded stream, "
      "published as VesselState over DDS",
      Run, AddReplayOptions);
}
