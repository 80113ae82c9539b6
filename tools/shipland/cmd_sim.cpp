// `shipland sim`: the single-process reference simulator.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/io/summary_json.hpp"
#include "shipland/io/trajectory_csv.hpp"
#include "shipland/launch/progress.hpp"
#include "shipland/sim/simulator.hpp"
#include "shipland/sim/summary.hpp"
#include "shipland/vessels/vessel_replay.hpp"
#include "shipland/vessels/vessel_source.hpp"

namespace shipland::tools {

namespace {

using launch::Progress;

struct SimOptions {
  std::string config;
  std::string out = "out/sim";
  bool progress = true;
  bool csv = true;
  std::optional<std::uint64_t> seed;
  std::optional<double> horizon_s;
};

// summary.json's "landing", and a line for people, where the scenario lands.
void AddLanding(const sim::Scenario& scenario, const std::optional<sim::TouchdownSample>& t,
                const sim::Summary& s, nlohmann::json& j) {
  if (!scenario.gear.on && !scenario.landing.on) return;
  j["landing"] = io::LandingToJson(scenario, t, s);
}

// The scenario with the command line's overrides, and a replay scenario's stream opened and
// checked as vessel_motion does; 0, or the exit code (said).
int LoadSim(const SimOptions& o, config::ScenarioConfig& cfg,
            std::optional<vessels::VesselReplay>& replay) {
  try {
    cfg = config::LoadScenarioFile(o.config);
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  for (const auto& w : cfg.warnings) spdlog::warn("{}", w);
  if (cfg.vessel_source.kind == config::VesselSourceConfig::Kind::kRos2Topic) {
    spdlog::error(
        "{}: vessel.source kind ros2_topic is a live topic: run the processes in "
        "realtime (shipland launch); shipland sim has no live source",
        o.config);
    return 2;
  }
  if (cfg.vessel_source.kind == config::VesselSourceConfig::Kind::kReplay) {
    try {
      replay.emplace(vessels::OpenVesselReplay(cfg.vessel_source));
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
    vessels::SayReplay(cfg.vessel_source, *replay);
  }
  sim::Scenario& scenario = cfg.scenario;
  if (o.seed) scenario.Reseed(*o.seed);
  if (o.horizon_s) {
    scenario.sim.horizon_s = *o.horizon_s;
    const double steps = *o.horizon_s / scenario.sim.control_dt_s;
    if (!(steps <= static_cast<double>(sim::kMaxControlSteps))) {
      spdlog::error("--horizon {}: {} control steps is not allowed: at most {}", *o.horizon_s,
                    steps, sim::kMaxControlSteps);
      return 2;
    }
  }
  return 0;
}

// The run's end: the landing line of a landing run, else the tracking figure; exit 1 for a run
// that diverged.
int SayOutcome(const sim::Summary& s, const sim::SummaryOptions& sopt,
               const sim::ControllerRole::Stats& cs, const nlohmann::json& j) {
  if (j.contains("landing")) {
    spdlog::log(j["landing"]["landed"].get<bool>() ? spdlog::level::info : spdlog::level::warn,
                "{}", io::LandingLine(j["landing"]));
  } else {
    spdlog::info("final e1 = [{:.4g} m, {:.4g}, {:.4g}, {:.4g} rad]; |z_e| < {} m from t = {}",
                 s.e1_final[0], s.e1_final[1], s.e1_final[2], s.e1_final[3], sopt.settle_band_m,
                 s.z_settle_time_s ? fmt::format("{:.3f} s", *s.z_settle_time_s)
                                   : std::string("never (outside at the end)"));
  }
  if (!s.finite) {
    spdlog::error(
        "the simulation diverged: a state, command or estimate became NaN or infinite at step "
        "{} (t = {:.3f} s)",
        s.first_non_finite_step.value_or(-1), s.first_non_finite_t_s);
    return 1;
  }
  // As the landing_controller process: a loop that left the relative envelope flew ABORT
  // from there on, and the run failed.
  if (cs.diverged_at_step >= 0) {
    spdlog::error("the loop diverged at step {}: {}", cs.diverged_at_step, cs.diverged_why);
    return 1;
  }
  return 0;
}

int RunSim(const SimOptions& o) {
  config::ScenarioConfig cfg;
  std::optional<vessels::VesselReplay> replay;
  if (const int rc = LoadSim(o, cfg, replay); rc != 0) return rc;
  sim::Scenario& scenario = cfg.scenario;
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    spdlog::error("{}: cannot create the output directory: {}", o.out, ec.message());
    return 1;
  }
  const std::string csv_path = (std::filesystem::path(o.out) / "trajectory.csv").string();
  const std::string summary_path = (std::filesystem::path(o.out) / "summary.json").string();

  try {
    const auto start = std::chrono::steady_clock::now();
    sim::Simulator simulator(scenario, replay ? &*replay : nullptr);
    sim::SummaryOptions sopt;
    sopt.horizon_s = static_cast<double>(simulator.control_steps()) * scenario.sim.control_dt_s;
    sim::SummaryAccumulator summary(sopt);
    std::optional<io::TrajectoryCsvWriter> csv;
    if (o.csv) csv.emplace(csv_path);
    Progress progress("sim", simulator.control_steps(), o.progress);
    spdlog::info("simulating {} s of {} in {} control steps of {} s (plant step {} s, seed {})",
                 sopt.horizon_s, o.config, simulator.control_steps(), scenario.sim.control_dt_s,
                 scenario.sim.plant_dt_s, scenario.sim.seed);
    for (;;) {
      const sim::StepRecord& r = simulator.record();
      if (csv) csv->Write(io::RowFromRecord(r));
      summary.Add(r);
      if ((r.k & 1023) == 0) progress.Update(r.k);
      if (simulator.Done()) break;
      simulator.Advance();
    }
    if (csv) csv->Close();
    progress.Finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const sim::Summary s = summary.Result();
    nlohmann::json j = io::SummaryToJson(s, sopt, scenario, io::RunInfo{o.config, "sim", wall});
    // The controller role's figures, under the names the landing_controller process reports.
    for (const auto& [name, value] : simulator.controller_figures()) j["controller"][name] = value;
    AddLanding(scenario, simulator.touchdown(), s, j);
    io::WriteJsonFile(summary_path, j);
    spdlog::info("wrote {} ({:.3f} s wall, {:.0f}x real time)",
                 o.csv ? csv_path + " and " + summary_path : summary_path, wall,
                 sopt.horizon_s / wall);
    return SayOutcome(s, sopt, simulator.controller_stats(), j);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace

Action AddSimCommand(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sub = app.add_subcommand(
      "sim",
      "Run a scenario in one process (the reference for every distributed run); writes "
      "DIR/trajectory.csv and DIR/summary.json");
  sub->add_option("config", o->config, "scenario file, e.g. configs/paper.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output directory")->capture_default_str();
  sub->add_option("--seed", o->seed,
                  "override simulation.seed, and the seeds of vessel.waves and vessel.sensor that "
                  "follow it (those the file does not give)");
  sub->add_option("--horizon", o->horizon_s, "override simulation.horizon_s (seconds)")
      ->check(CLI::Range(1.0e-9, 1.0e9));
  sub->add_flag("!--no-progress", o->progress, "do not show progress on stderr");
  sub->add_flag("!--no-csv", o->csv,
                "do not write trajectory.csv (summary.json only; for timing the models)");
  return [o] { return RunSim(*o); };
}

}  // namespace shipland::tools
