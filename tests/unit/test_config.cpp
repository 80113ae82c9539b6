// Scenario files: the paper's loads; each class of bad input is refused with a message that
// names the file, the line and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "text_fixture.hpp"

using namespace shipland::config;

namespace {
const std::string kPaperPath = std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml";

std::string PaperText() {
  return shipland::testing::ReadText(kPaperPath);
}

// The paper's text with one substring replaced (which must be there).
std::string With(const std::string& from, const std::string& to) {
  return shipland::testing::Replaced(PaperText(), from, to);
}

std::string ErrorOf(const std::string& text) {
  return shipland::testing::RefusalOf([&] { LoadScenarioText(text, "bad.yaml"); });
}

void ExpectRefused(const std::string& text, const std::vector<std::string>& parts) {
  const std::string msg = ErrorOf(text);
  EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;  // file and line first
  for (const auto& p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
}
}  // namespace

TEST(Config, PaperLoadsWithEverySectionIvNumber) {
  const ScenarioConfig c = LoadScenarioFile(kPaperPath);
  const auto& s = c.scenario;
  EXPECT_EQ(s.quadrotor.mass_kg, 2.0);
  EXPECT_EQ(s.quadrotor.inertia_kgm2.z(), 2.4832);
  EXPECT_NEAR(s.quadrotor_initial.eta_rad.x(), -9.7 * M_PI / 180, 1e-15);
  EXPECT_NEAR(s.quadrotor_initial.Omega_B_radps.z(), 5.73 * M_PI / 180, 1e-15);
  EXPECT_EQ(s.vessel.m22_kg, 250.0);
  EXPECT_EQ(s.vessel.d44, 50.0);
  EXPECT_EQ(s.vessel_initial.psi2_rad, 2.0);
  EXPECT_EQ(s.vessel_disturbance.beta.y(), 1.75);
  EXPECT_EQ(s.quadrotor_disturbance.torque_quadratic.z(), 0.15);
  EXPECT_EQ(s.controller.k2[1], 3.5);
  EXPECT_EQ(s.controller.bounds.lower[1], -2.0);
  EXPECT_EQ(s.controller.bounds.upper[0], 10.0);
  EXPECT_EQ(s.observer.L[3], 0.3);
  EXPECT_EQ(s.ControlSteps(), 60000);
  EXPECT_EQ(c.timing.mode, TimingMode::kLockstep);
  // Theorem 1 is a warning, not a refusal (docs/modelling.md M6).
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("observer.L"), std::string::npos);
  EXPECT_NE(c.warnings[0].find("Theorem 1"), std::string::npos);
}

// The command line's overrides, resolved once into typed values (every process and command
// reads them through ApplyOverrides); a bad one names its option and what it allows.
TEST(Config, CommandLineOverridesAreResolvedOnceIntoTypedValues) {
  ScenarioConfig c = LoadScenarioFile(kPaperPath, {"realtime", 2.5, "landing_controller", ""});
  EXPECT_EQ(c.timing.mode, shipland::sim::TimingMode::kRealtime);
  EXPECT_EQ(c.timing.startup_timeout_s, 2.5);
  EXPECT_EQ(c.standby.components, std::vector<std::string>{"landing_controller"});
  EXPECT_TRUE(c.standby.restart.empty());
  const ScenarioConfig unchanged = LoadScenarioFile(kPaperPath, {});
  EXPECT_EQ(unchanged.timing.mode, LoadScenarioFile(kPaperPath).timing.mode);
  EXPECT_EQ(unchanged.timing.startup_timeout_s, 10.0);
  try {
    ApplyOverrides(c, {"fast", 0.0, "", ""});
    FAIL() << "a timing mode that is not one was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("--mode: timing mode 'fast' is not allowed: must be one of "
                                   "lockstep, realtime"),
        std::string::npos)
        << e.what();
  }
  try {
    ApplyOverrides(c, {"", 0.0, "", "quadrotor_plant"});
    FAIL() << "a plant that restarts was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--restart"), std::string::npos) << e.what();
  }
}

TEST(Config, TheoremWarningGoesAwayWithLargeEnoughL) {
  const auto c = LoadScenarioText(With("L: [0.3, 0.3, 0.3, 0.3]", "L: [0.5, 0.6, 0.7, 0.8]"), "x");
  EXPECT_TRUE(c.warnings.empty());
}

// A vessel in waves: read with its defaults, and refused with a replay source or bad values.
TEST(Config, WavesReadWithTheirDefaultsAndRefusedWhereTheyCannotApply) {
  const std::string src = SHIPLAND_SOURCE_DIR;
  const auto cfg = shipland::config::LoadScenarioFile(src + "/configs/sea_state_4.yaml");
  const auto& w = cfg.scenario.waves;
  EXPECT_TRUE(w.on);
  EXPECT_DOUBLE_EQ(w.sea.Hs_m, 2.5);
  EXPECT_DOUBLE_EQ(w.sea.Tp_s, 9.0);
  EXPECT_NEAR(w.sea.heading_rad, 150.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(w.sea.ship_speed_mps, 5.0);
  EXPECT_EQ(w.sea.seed, cfg.scenario.sim.seed) << "the sea's seed defaults to simulation.seed";
  EXPECT_DOUBLE_EQ(w.response.roll.wn_radps, shipland::core::ShipResponse{}.roll.wn_radps);
  EXPECT_FALSE(shipland::config::LoadScenarioFile(src + "/configs/paper.yaml").scenario.waves.on);
  // `shipland sim --seed`: the sea and the sensor follow simulation.seed unless the file gives
  // their own.
  auto reseeded = cfg.scenario;
  reseeded.Reseed(7);
  EXPECT_EQ(reseeded.waves.sea.seed, 7u);
  EXPECT_EQ(reseeded.sensor.params.seed, 1007u);
  auto given = cfg.scenario;
  given.waves.seed_given = given.sensor.seed_given = true;
  given.Reseed(7);
  EXPECT_EQ(given.waves.sea.seed, cfg.scenario.waves.sea.seed);
  EXPECT_EQ(given.sensor.params.seed, cfg.scenario.sensor.params.seed);
  const std::string text = shipland::testing::ReadText(src + "/configs/sea_state_4.yaml");
  using shipland::testing::RefusalOf;
  using shipland::testing::Replaced;
  auto load = [&](const std::string& t) {
    return [t, src] { shipland::config::LoadScenarioText(t, src + "/configs/s.yaml"); };
  };
  auto refused_with = [](const std::string& refusal, const std::string& text) {
    EXPECT_NE(refusal.find(text), std::string::npos) << refusal;
  };
  refused_with(RefusalOf(load(Replaced(text, "  waves:",
                                       "  source: {kind: replay, file: " + src +
                                           "/configs/vessel_jonswap_hs0.2_tp8.csv}\n  waves:"))),
               "vessel.waves: is not allowed with vessel.source kind replay");
  refused_with(RefusalOf(load(Replaced(text, "tp_s: 9.0", "tp_s: 0"))),
               "vessel.waves.tp_s: 0 is not allowed: must be > 0");
  refused_with(RefusalOf(load(Replaced(text, "components: 200", "components: 2.5"))),
               "vessel.waves.components: 2.5 is not allowed");
  refused_with(
      RefusalOf(load(Replaced(text, "heading_deg: 150", "heading_deg: 150\n    swell: 1"))),
      "swell");
  refused_with(RefusalOf(load(Replaced(text, "rate_hz: 50", "rate_hz: 300"))),
               "vessel.sensor.rate_hz: 300 is not allowed: its period must be a whole number");
  refused_with(RefusalOf(load(Replaced(text, "latency_s: 0.05", "latency_s: 0.0505"))),
               "vessel.sensor.latency_s: 0.0505 is not allowed");
  refused_with(RefusalOf(load(Replaced(text, "  waves:",
                                       "  source: {kind: replay, file: " + src +
                                           "/configs/vessel_jonswap_hs0.2_tp8.csv}\n  waves_:"))),
               "vessel.sensor: is not allowed with vessel.source kind replay");
}

// landing: a hold too low for the descent is refused at its key, with the least height.
TEST(Config, ALandingWhoseHoldIsTooLowIsRefusedWithTheLeastHeight) {
  const std::string src = SHIPLAND_SOURCE_DIR;
  const std::string text = shipland::testing::ReadText(src + "/configs/paper.yaml") +
                           "landing: {hold_height_m: 0.5, descent_speed_mps: 1.0}\n";
  const std::string why = shipland::testing::RefusalOf(
      [&] { shipland::config::LoadScenarioText(text, src + "/configs/low.yaml"); });
  EXPECT_NE(why.find("landing.hold_height_m: 0.5 is not allowed"), std::string::npos) << why;
  EXPECT_NE(why.find("the hold must be at least"), std::string::npos) << why;
  const auto ok = shipland::config::LoadScenarioText(
      shipland::testing::ReadText(src + "/configs/paper.yaml") + "landing: {}\n", src + "/l.yaml");
  EXPECT_TRUE(ok.scenario.landing.on);
  EXPECT_DOUBLE_EQ(ok.scenario.landing.descent.hold_height_m, 3.0);
}

TEST(Config, UnknownKeyRefused) {
  ExpectRefused(With("  mass_kg: 2.0", "  mass_kg: 2.0\n  mas_kg: 2.0"),
                {"quadrotor.mas_kg", "unknown key", "mass_kg"});
  ExpectRefused(PaperText() + "extra_section: 1\n", {"extra_section", "unknown key"});
}

TEST(Config, MissingKeyRefused) {
  ExpectRefused(With("  gravity_mps2: 9.8", "  # gravity removed"),
                {"missing key 'quadrotor.gravity_mps2'"});
  ExpectRefused(With("d44: 50.0", "dd: 50.0"), {"vessel.damping.d44"});
}

TEST(Config, WrongTypeRefused) {
  ExpectRefused(With("mass_kg: 2.0", "mass_kg: two"),
                {"quadrotor.mass_kg", "'two' is not a number"});
  ExpectRefused(With("k1: [0.01, 0.1, 1.0, 2.0]", "k1: [0.01, 0.1, 1.0]"),
                {"controller.k1", "list of 4 numbers"});
  ExpectRefused(With("seed: 1", "seed: -3"), {"simulation.seed", "whole number"});
  ExpectRefused(With("mode: lockstep", "mode: fast"), {"timing.mode", "lockstep, realtime"});
  ExpectRefused(With("  inertia: {m11_kg", "  inertia: 3\n  x: {m11_kg"),
                {"vessel.inertia", "mapping"});
}

// ":N:" for the 1-based line of the first occurrence of text in the paper's file.
std::string LineOf(const std::string& text) {
  const std::string t = PaperText();
  const auto pos = t.find(text);
  return ":" + std::to_string(1 + std::count(t.begin(), t.begin() + pos, '\n')) + ":";
}

TEST(Config, RealtimeSettingsReadAndRefused) {
  const auto c =
      shipland::config::LoadScenarioText(PaperText() +
                                             "realtime:\n  components:\n    - {name: "
                                             "landing_controller, priority: 70, cpus: [1, 0]}\n",
                                         "rt.yaml");
  ASSERT_NE(c.realtime.For("landing_controller"), nullptr);
  EXPECT_EQ(c.realtime.For("landing_controller")->priority, 70);
  EXPECT_EQ(c.realtime.For("landing_controller")->cpus, (std::vector<int>{1, 0}));
  EXPECT_EQ(c.realtime.For("quadrotor_plant"), nullptr);
  EXPECT_FALSE(c.realtime.best_effort);
  auto rt = [](const std::string& item) {
    return PaperText() + "realtime:\n  components:\n    - " + item + "\n";
  };
  ExpectRefused(rt("{name: autopilot, priority: 5}"),
                {"realtime.components[0].name", "autopilot", "quadrotor_plant"});
  ExpectRefused(rt("{name: quadrotor_plant, priority: 100}"),
                {"realtime.components[0].priority", "1 to 99"});
  ExpectRefused(rt("{name: quadrotor_plant, cpus: [-1]}"),
                {"realtime.components[0].cpus[0]", "CPU number"});
  ExpectRefused(rt("{name: quadrotor_plant, nice: 3}"), {"nice", "unknown key"});
  ExpectRefused(PaperText() + "realtime: {on_refusal: maybe}\n",
                {"realtime.on_refusal", "fail, continue"});
}

// timing.status_rate_hz: read in realtime (into the scenario the roles see), refused above the
// control rate, for a period of no whole number of steps, and in lockstep.
TEST(Config, StatusRateReadAndRefused) {
  const std::string lockstep =
      "  mode: lockstep           # lockstep | realtime (`shipland launch --mode` overrides)";
  auto rt = [&](const std::string& rate) {
    return With(lockstep, "  mode: realtime\n  status_rate_hz: " + rate);
  };
  EXPECT_DOUBLE_EQ(shipland::config::LoadScenarioText(rt("50"), "s.yaml").scenario.status_rate_hz,
                   50.0);
  EXPECT_DOUBLE_EQ(
      shipland::config::LoadScenarioText(PaperText(), "s.yaml").scenario.status_rate_hz, 0.0);
  ExpectRefused(rt("2000"),
                {"timing.status_rate_hz", "2000", "at most the control rate (1000 Hz)"});
  ExpectRefused(rt("0"), {"timing.status_rate_hz", "above 0"});
  ExpectRefused(rt("300"), {"timing.status_rate_hz", "whole control steps"});
  ExpectRefused(With(lockstep, "  mode: lockstep\n  status_rate_hz: 50"),
                {"timing.status_rate_hz", "is for timing.mode realtime"});
}

// standby: read into the scenario the roles and the gates see; a component that cannot run one,
// one named twice, a failover time out of range and an unknown key refused naming what is
// allowed; a realtime standby vessel source refused where the run is checked.
TEST(Config, StandbyReadAndRefused) {
  auto sb = [](const std::string& body) { return PaperText() + "standby: " + body + "\n"; };
  const auto c = shipland::config::LoadScenarioText(
      sb("{components: [landing_controller, disturbance_observer], failover_s: 0.02}"), "s.yaml");
  EXPECT_TRUE(c.standby.Has("landing_controller"));
  EXPECT_TRUE(c.standby.Has("disturbance_observer"));
  EXPECT_FALSE(c.standby.Has("vessel_motion"));
  EXPECT_DOUBLE_EQ(c.FailoverS(), 0.02);
  EXPECT_DOUBLE_EQ(shipland::config::LoadScenarioText(PaperText(), "s.yaml").FailoverS(),
                   0.01);  // ten control periods
  ExpectRefused(sb("{components: [quadrotor_plant]}"),
                {"standby.components[0]", "the plant is the vehicle itself"});
  ExpectRefused(sb("{components: [landing_controller, landing_controller]}"),
                {"standby.components[1]", "named twice"});
  ExpectRefused(sb("{components: landing_controller}"), {"standby.components", "a list"});
  ExpectRefused(sb("{failover_s: 0}"), {"standby.failover_s", "> 0"});
  ExpectRefused(sb("{restart: always}"), {"standby.restart", "mapping"});
  ExpectRefused(sb("{restart: {landing_controller: always}}"),
                {"standby.restart.landing_controller", "on-failure"});
  ExpectRefused(sb("{restart: {quadrotor_plant: on-failure}}"),
                {"standby.restart.quadrotor_plant", "the plant is the vehicle itself"});
  ExpectRefused(sb("{state_period_s: -1}"), {"standby.state_period_s", "> 0"});
  const auto r = shipland::config::LoadScenarioText(
      sb("{components: [landing_controller], restart: {landing_controller: on-failure, "
         "disturbance_observer: never}, state_period_s: 0.05}"),
      "s.yaml");
  EXPECT_TRUE(r.standby.Restarts("landing_controller"));
  EXPECT_FALSE(r.standby.Restarts("disturbance_observer"));
  EXPECT_DOUBLE_EQ(r.standby.state_period_s, 0.05);
  auto no_standby = shipland::config::LoadScenarioText(
      sb("{components: [landing_controller], restart: {disturbance_observer: on-failure}}"),
      "s.yaml");
  try {
    shipland::config::CheckStandby(no_standby, "s.yaml");
    ADD_FAILURE() << "a restart without a standby was not refused";
  } catch (const shipland::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("standby.restart: disturbance_observer"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("add it to standby.components"), std::string::npos);
  }
  auto realtime = shipland::config::LoadScenarioText(sb("{components: [vessel_motion]}"), "s.yaml");
  realtime.timing.mode = shipland::sim::TimingMode::kRealtime;
  try {
    shipland::config::CheckStandby(realtime, "--standby");
    ADD_FAILURE() << "a realtime standby vessel source was not refused";
  } catch (const shipland::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("runs in lockstep only"), std::string::npos) << e.what();
  }
}

TEST(Config, NonPositiveMassOrInertiaRefused) {
  ExpectRefused(With("mass_kg: 2.0", "mass_kg: -2.0"),
                {LineOf("mass_kg: 2.0"), "quadrotor.mass_kg", "-2.0", "> 0"});
  ExpectRefused(With("mass_kg: 2.0", "mass_kg: 0"), {"quadrotor.mass_kg", "> 0"});
  ExpectRefused(With("[1.2416, 1.2416, 2.4832]", "[1.2416, 0.0, 2.4832]"),
                {"quadrotor.inertia_kgm2[1]", "> 0"});
  ExpectRefused(With("m33_kg: 90.0", "m33_kg: -90.0"), {"vessel.inertia.m33_kg", "> 0"});
}

TEST(Config, NonPositiveGainRefused) {
  ExpectRefused(With("k1: [0.01,", "k1: [0.0,"), {"controller.k1[0]", "> 0"});
  ExpectRefused(With("k2: [1.0, 3.5", "k2: [1.0, -3.5"), {"controller.k2[1]", "> 0"});
  ExpectRefused(With("L: [0.3, 0.3, 0.3, 0.3]", "L: [0.3, 0.3, 0.3, 0]"), {"observer.L[3]", "> 0"});
}

TEST(Config, BoundsWithLowerAboveUpperRefused) {
  ExpectRefused(With("lower: [0.0, -2.0, -2.0, -6.0]", "lower: [0.0, -2.0, 7.0, -6.0]"),
                {"controller.saturation.lower[2]", "7", "upper[2]", "6"});
}

TEST(Config, PitchOutsideOpenIntervalRefused) {
  ExpectRefused(With("attitude_deg: [-9.7, 9.7, 0.0]", "attitude_deg: [-9.7, 90, 0.0]"),
                {"quadrotor.initial.attitude_deg[1]", "90", "-90 and 90"});
  ExpectRefused(With("attitude_deg: [-9.7, 9.7, 0.0]", "attitude_deg: [-9.7, -95.5, 0.0]"),
                {"quadrotor.initial.attitude_deg[1]", "-95.5"});
}

TEST(Config, StepsMustDivide) {
  ExpectRefused(With("control_dt_s: 0.001", "control_dt_s: 0.0015"),
                {"simulation.control_dt_s", "multiple of plant_dt_s"});
}

TEST(Config, FileProblemsRefused) {
  try {
    LoadScenarioFile("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: cannot open"),
              std::string::npos);
  }
  EXPECT_NE(ErrorOf("").find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf("simulation: [1, 2\n").find("not valid YAML"), std::string::npos);
}

// Findings of fuzzing the scenario reader (tests/fuzz/regressions/scenario): refused with
// file:line, never an abort.
TEST(Config, AKeyThatIsNotAPlainNameIsRefusedWithItsLine) {
  ExpectRefused("[a, b]: 1\n" + PaperText(), {"bad.yaml:1:1", "a key is a list"});
  ExpectRefused(With("  mass_kg: 2.0", "  {x: 1}: 2\n  mass_kg: 2.0"),
                {"quadrotor", "a key is a mapping"});
}

TEST(Config, ADuplicateKeyIsRefusedNamingBothLines) {
  // Whichever comes first, the other is never silently taken or ignored.
  const std::string twice = With("  mass_kg: 2.0", "  mass_kg: 2.0\n  mass_kg: -5.0");
  const std::string msg = ErrorOf(twice);
  EXPECT_NE(msg.find("quadrotor.mass_kg: given twice (first at line"), std::string::npos) << msg;
  const auto line = [&](const std::string& key) {
    std::istringstream in(twice);
    std::string l;
    for (int n = 1; std::getline(in, l); ++n) {
      if (l.find(key) != std::string::npos) return n;
    }
    return -1;
  };
  const int first = line("mass_kg: 2.0"), second = line("mass_kg: -5.0");
  EXPECT_EQ(msg.rfind("bad.yaml:" + std::to_string(second) + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find("first at line " + std::to_string(first) + " as '2.0', here as '-5.0')"),
            std::string::npos)
      << msg;
  ExpectRefused("seed: 1\nseed: 2\n",
                {"bad.yaml:2:1", "seed: given twice (first at line 1 as '1', here as '2')"});
}

TEST(Config, SizesBeyondWhatARunCanHoldAreRefusedWithWhatIsAllowed) {
  ExpectRefused(With("horizon_s: 60.0", "horizon_s: 1.0e5"),
                {"simulation.horizon_s", "100000 is not allowed", "1e+08 steps, at most 10000000"});
  ExpectRefused(With("horizon_s: 60.0", "horizon_s: 1.0e12"), {"at most 1e9 s"});
  ExpectRefused(With("plant_dt_s: 0.001", "plant_dt_s: 1.0e-300"),
                {"simulation.plant_dt_s", "at most 1000 plant steps per control step"});
  // Times end in clocks and timers that count nanoseconds in 64 bits.
  ExpectRefused(With("horizon_s: 60.0", "horizon_s: 1.0e300"),
                {"simulation.horizon_s", "at most 1e9 s"});
  ExpectRefused(With("startup_timeout_s: 10.0", "startup_timeout_s: 1.0e300"),
                {"timing.startup_timeout_s", "at most 1e9 s"});
  // A text over 1 MiB is refused before it is parsed.
  const std::string big = PaperText() + "# " + std::string(1u << 20, 'x') + "\n";
  const std::string msg = ErrorOf(big);
  EXPECT_NE(msg.find("bytes is not allowed: at most 1048576 bytes"), std::string::npos) << msg;
}

// docs/scenario.md lists every key the scenario reader knows, and no other: read the paper's
// scenario with every optional section and a fault of each kind, collect the keys the readers
// looked for, and compare them with the reference's table.
TEST(Config, TheReferenceListsEveryKeyTheReaderKnows) {
  const std::string src(SHIPLAND_SOURCE_DIR);
  std::set<std::string> documented;
  {
    std::ifstream doc(src + "/docs/scenario.md");
    std::string line;
    while (std::getline(doc, line)) {
      if (line.rfind("| `", 0) != 0) continue;
      const auto end = line.find('`', 3);
      documented.insert(line.substr(3, end - 3));
    }
  }
  ASSERT_GT(documented.size(), 50u) << "no key table in docs/scenario.md";
  std::string every = shipland::testing::ReadText(src + "/configs/paper.yaml") + R"(
monitoring: {metrics_port: 9100, metrics_bind: 127.0.0.1}
failsafe: {envelope: {}, relative_envelope: {}}
faults:
  - {kind: freeze, target: vessel_motion, at_s: 1, duration_s: 1}
  - {kind: kill, target: landing_controller, at_s: 2}
  - {kind: drop, topic: VesselState, at_s: 1, duration_s: 1}
  - {kind: delay, topic: VesselState, at_s: 1, duration_s: 1, delay_s: 0.1}
  - {kind: corrupt, topic: VesselState, field: z2_m, at_s: 1, duration_s: 1}
  - {kind: second_writer, topic: ControlCommand, at_s: 1, duration_s: 1}
landing:
  hold_height_m: 3
  touchdown_height_m: 0.2
  descent_speed_mps: 0.8
  touchdown_speed_mps: 0.3
  max_accel_mps2: 0.5
  descent_start_s: 5
  final_height_m: 1
  retry_after_s: 5
  point_m: [0.5, 0]
  horizontal: {position_gain_per_s2: 1, velocity_gain_per_s: 2, max_tilt_deg: 15, filter_radps: 10}
  limits: {sink_speed_mps: 0.5, miss_distance_m: 0.5, deck_roll_deg: 2.5, deck_pitch_deg: 1.5,
           deck_heave_rate_mps: 1}
  window:
    margin: 0.8
    sigmas: 1
    spread_s: 0.5
    commit_s: 0.5
    predictor: {sample_dt_s: 0.2, order: 20, window_s: 60, refit_every_s: 1, first_fit_s: 30}
realtime:
  on_refusal: continue
  components:
    - {name: quadrotor_plant, priority: 80, cpus: [1], lock_memory: true, prefault_kib: 512}
standby: {components: [landing_controller, disturbance_observer, vessel_motion], failover_s: 0.02, startup_grace_s: 1,
          restart: {landing_controller: on-failure, disturbance_observer: never, vessel_motion: never},
          state_period_s: 0.2, rejoin_timeout_s: 5}
)";
  every =
      shipland::testing::Replaced(every, "controller:\n", "controller:\n  anti_windup: false\n");
  every = shipland::testing::Replaced(every, "disturbance:\n", R"(disturbance:
  wind: {speed_mps: 10, from_deg: 30, height_m: 10, turbulence_intensity: 1, seed: 4, over_deck: true,
         gust: {speed_mps: 3, from_deg: 90, start_s: 20, rise_s: 0.5}}
  airwake: {hangar_ahead_m: 10, hangar_height_m: 6, hangar_width_m: 12, deficit: 0.5, recovery_heights: 2,
            downwash: 0.1, intensity: 0.15, shear_heights: 0.3, seed: 5}
)");
  every = shipland::testing::Replaced(every, "quadrotor:\n", R"(quadrotor:
  rotor_lag: {thrust_time_constant_s: 0.03, torque_time_constant_s: [0.03, 0.03, 0.05]}
  drag: {cd_area_m2: [0.03, 0.03, 0.05], air_density_kgpm3: 1.225, center_of_pressure_m: [0, 0, 0.02]}
  gear: {height_m: 0.2, half_span_m: 0.25, stiffness_N_per_m: 2000, damping_Ns_per_m: 45,
         friction_Ns_per_m: 20, friction_coefficient: 0.8}
)");
  const std::string replay =
      shipland::testing::Replaced(every, "vessel:\n",
                                  "vessel:\n  source: {kind: replay, file: " + src +
                                      "/configs/vessel_jonswap_hs0.2_tp8.csv, noise: measured, "
                                      "latency_s: 0.05, smoothing_hz: 0.5}\n");
  // A vessel in waves is not replayed: its keys in a second text.
  const std::string waves = shipland::testing::Replaced(every, "vessel:\n", R"(vessel:
  waves:
    hs_m: 2.5
    tp_s: 9
    peak_enhancement: 3.3
    heading_deg: 150
    ship_speed_mps: 5
    components: 100
    seed: 3
    response:
      heave: {natural_frequency_radps: 0.8, damping_ratio: 0.3, gain: 1}
      roll: {natural_frequency_radps: 0.5, damping_ratio: 0.1, gain: 0.6}
      pitch: {natural_frequency_radps: 0.9, damping_ratio: 0.3, gain: 0.5}
  sensor:
    rate_hz: 50
    latency_s: 0.05
    heave_noise_m: 0.05
    heave_noise_fraction: 0.05
    heave_rate_noise_mps: 0.02
    heave_acc_noise_mps2: 0.05
    attitude_noise_deg: 0.05
    attitude_rate_noise_degps: 0.1
    heave_bias_m: 0.01
    roll_bias_deg: 0.1
    pitch_bias_deg: -0.1
    seed: 9
  estimator:
    on: true
    latency_s: 0.05
    period_s: 0
    damping: 0.3
    adapt_window_s: 60
    heave_noise_m: 0.05
    heave_rate_noise_mps: 0.02
    heave_acc_noise_mps2: 0.05
    attitude_noise_deg: 0.05
    attitude_rate_noise_degps: 0.1
    fuse_heave_rate: true
    fuse_heave_acc: true
    fuse_attitude_rates: true
)");
  shipland::config::KnownKeys known;
  shipland::config::LoadScenarioText(replay, src + "/configs/every_key.yaml");
  shipland::config::LoadScenarioText(waves, src + "/configs/every_key_waves.yaml");
  // A live source is realtime: its keys in a third text.
  std::string live = shipland::testing::Replaced(
      every, "vessel:\n",
      "vessel:\n  source: {kind: ros2_topic, topic: /ship/odom, max_age_s: 0.25}\n");
  live = shipland::testing::Replaced(live, "  mode: lockstep", "  mode: realtime");
  shipland::config::LoadScenarioText(live, src + "/configs/every_key_live.yaml");
  std::vector<std::string> undocumented, unknown;
  for (const auto& k : known.keys()) {
    if (documented.count(k) == 0) undocumented.push_back(k);
  }
  for (const auto& k : documented) {
    if (known.keys().count(k) == 0) unknown.push_back(k);
  }
  EXPECT_TRUE(undocumented.empty()) << "keys the reader knows that docs/scenario.md does not list: "
                                    << ::testing::PrintToString(undocumented);
  EXPECT_TRUE(unknown.empty()) << "keys docs/scenario.md lists that the reader does not know: "
                               << ::testing::PrintToString(unknown);
}

// disturbance.airwake is of a wind (refused without one, naming both), its numbers within their
// ranges; a gust needs its speed, direction and start.
TEST(Config, AnAirwakeOrAGustTheFileGetsWrongIsRefusedByName) {
  ExpectRefused(With("disturbance:\n", "disturbance:\n  airwake: {}\n"),
                {"disturbance.airwake", "needs disturbance.wind"});
  const std::string wind = "disturbance:\n  wind: {speed_mps: 10, from_deg: 0}\n";
  ExpectRefused(With("disturbance:\n", wind + "  airwake: {deficit: 1.5}\n"),
                {"disturbance.airwake.deficit", "within [0, 1]"});
  ExpectRefused(With("disturbance:\n", wind + "  airwake: {hangar_height_m: 0}\n"),
                {"disturbance.airwake.hangar_height_m"});
  ExpectRefused(With("disturbance:\n", wind + "  airwake: {hangar_widht_m: 3}\n"),
                {"disturbance.airwake.hangar_widht_m", "unknown key"});
  ExpectRefused(With("disturbance:\n",
                     "disturbance:\n  wind: {speed_mps: 10, from_deg: 0, gust: {speed_mps: 3, "
                     "from_deg: 0}}\n"),
                {"disturbance.wind.gust.start_s"});
  const auto ok = LoadScenarioText(With("disturbance:\n", wind + "  airwake: {}\n"), "ok.yaml");
  EXPECT_TRUE(ok.scenario.airwake.on);
  EXPECT_EQ(ok.scenario.airwake.params.seed, ok.scenario.sim.seed + 3000);
}
