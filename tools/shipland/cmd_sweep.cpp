// `shipland sweep`: many single-process landings (sim/outcome.hpp) over seeds and a grid of
// scenario values, on all cores; one row per run in DIR/sweep.csv and DIR/sweep.json with the
// figures per variant, and the figures' PNGs.
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>

#include "commands.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/io/summary_json.hpp"
#include "shipland/launch/progress.hpp"
#include "shipland/sim/outcome.hpp"

namespace shipland::tools {

namespace {

struct SweepOptions {
  std::string config;
  std::string seeds = "1..10";
  std::vector<std::string> sets;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::string out = "out/sweep";
  std::optional<double> horizon_s;
  double settle_s = 1.0;
  bool progress = true;
  bool plot = true;
};

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

// One point of the grid: its values (one per axis) and the scenario they make.
struct Variant {
  std::string label;  // "vessel.waves.hs_m=2.5 controller.saturation.upper=[...]" or "base"
  std::vector<std::string> values;
  config::ScenarioConfig config;
};

struct Run {
  std::size_t variant = 0;
  std::uint64_t seed = 0;
  sim::LandingOutcome outcome;
  double wall_s = 0.0;
};

// "A..B" or "A": the seeds; throws std::invalid_argument with what is allowed.
std::vector<std::uint64_t> ParseSeeds(const std::string& text) {
  const auto dots = text.find("..");
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("--seeds " + text + ": expected A..B or A, whole numbers >= 0");
    }
    return std::stoull(s);
  };
  const std::uint64_t a = number(text.substr(0, dots));
  const std::uint64_t b = dots == std::string::npos ? a : number(text.substr(dots + 2));
  if (b < a || b - a >= 1000000) {
    throw std::invalid_argument("--seeds " + text + ": B must be at least A, at most 10^6 seeds");
  }
  std::vector<std::uint64_t> out;
  for (std::uint64_t s = a; s <= b; ++s) out.push_back(s);
  return out;
}

// "key.path=v1,v2": an axis; throws std::invalid_argument.
Axis ParseSet(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument("--set " + text +
                                ": expected KEY=V1,V2,... with KEY a scenario "
                                "key such as vessel.waves.hs_m (docs/scenario.md)");
  }
  Axis a{text.substr(0, eq), {}};
  // Values split at the commas outside brackets: "[0, -2],[0, -4]" is two lists.
  std::string item;
  int depth = 0;
  for (const char c : text.substr(eq + 1) + ",") {
    depth += c == '[' ? 1 : c == ']' ? -1 : 0;
    if (c != ',' || depth > 0) {
      item += c;
      continue;
    }
    if (item.empty()) throw std::invalid_argument("--set " + text + ": an empty value");
    a.values.push_back(item);
    item.clear();
  }
  return a;
}

// The scenario file with key set to value (YAML), read and checked as the file would be.
config::ScenarioConfig Apply(const std::string& file, const std::vector<Axis>& axes,
                             const std::vector<std::string>& values) {
  YAML::Node root = YAML::LoadFile(file);
  for (std::size_t i = 0; i < axes.size(); ++i) {
    YAML::Node cur = root;
    std::string key = axes[i].key;
    for (std::size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1)) {
      YAML::Node child = cur[key.substr(0, dot)];
      cur.reset(child);
    }
    cur[key] = YAML::Load(values[i]);
  }
  std::string label;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    label += (i ? " " : "") + axes[i].key + "=" + values[i];
  }
  return config::LoadScenarioText(YAML::Dump(root),
                                  label.empty() ? file : file + " (" + label + ")");
}

std::vector<Variant> MakeGrid(const SweepOptions& o, const std::vector<Axis>& axes) {
  // The file as `shipland sim` reads it first (its size bound, its errors), then each point.
  const config::ScenarioConfig base = config::LoadScenarioFile(o.config);
  std::vector<Variant> out;
  std::vector<std::size_t> at(axes.size(), 0);
  for (;;) {
    Variant v;
    for (std::size_t i = 0; i < axes.size(); ++i) v.values.push_back(axes[i].values[at[i]]);
    for (std::size_t i = 0; i < axes.size(); ++i) {
      v.label += (i ? " " : "") + axes[i].key + "=" + v.values[i];
    }
    if (v.label.empty()) v.label = "base";
    v.config = axes.empty() ? base : Apply(o.config, axes, v.values);
    if (o.horizon_s) {
      if (!(*o.horizon_s / v.config.scenario.sim.control_dt_s <=
            static_cast<double>(sim::kMaxControlSteps))) {
        throw std::invalid_argument("--horizon: more than " +
                                    std::to_string(sim::kMaxControlSteps) + " control steps");
      }
      v.config.scenario.sim.horizon_s = *o.horizon_s;
    }
    out.push_back(std::move(v));
    std::size_t i = 0;
    while (i < axes.size() && ++at[i] == axes[i].values.size()) at[i++] = 0;
    if (i == axes.size()) break;
  }
  return out;
}

// Every run of the grid on o.jobs threads, progress on stderr.
std::vector<Run> RunAll(const SweepOptions& o, const std::vector<Variant>& grid,
                        const std::vector<std::uint64_t>& seeds) {
  std::vector<Run> runs;
  for (std::size_t v = 0; v < grid.size(); ++v) {
    for (const auto s : seeds) runs.push_back(Run{v, s, {}, 0.0});
  }
  std::atomic<std::size_t> next{0}, done{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < runs.size();) {
      const auto start = std::chrono::steady_clock::now();
      sim::Scenario s = grid[runs[i].variant].config.scenario;
      s.Reseed(runs[i].seed);
      try {
        runs[i].outcome = sim::FlyLanding(s, o.settle_s);
      } catch (const std::exception& e) {
        runs[i].outcome.failure = std::string("error: ") + e.what();
      }
      runs[i].wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < std::min<std::size_t>(o.jobs, runs.size()); ++j) pool.emplace_back(work);
  launch::Progress progress("sweep", static_cast<std::int64_t>(runs.size()), o.progress);
  while (done.load() < runs.size()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    progress.Update(static_cast<std::int64_t>(done.load()));
  }
  for (auto& t : pool) t.join();
  progress.Finish();
  return runs;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// The Wilson score interval of k successes in n runs at 95 % (z = 1.96): [low, high].
std::pair<double, double> Wilson(double k, double n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = k / n, z2n = z * z / n;
  const double mid = (p + z2n / 2.0) / (1.0 + z2n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2n / (4.0 * n)) / (1.0 + z2n);
  return {std::max(0.0, mid - half), std::min(1.0, mid + half)};
}

// The limits a variant's touchdowns are judged by (landing.limits), in sweep.csv's units.
nlohmann::json LimitsOf(const sim::TouchdownLimits& l) {
  return {{"sink_speed_mps", l.sink_speed_mps},
          {"miss_distance_m", l.miss_distance_m},
          {"deck_roll_deg", l.deck_roll_rad * kDeg},
          {"deck_pitch_deg", l.deck_pitch_rad * kDeg},
          {"deck_heave_rate_mps", l.deck_heave_rate_mps}};
}

// The figures of one variant's runs.
nlohmann::json Figures(const std::vector<const Run*>& runs) {
  std::vector<double> sink, miss, roll, pitch, land;
  std::int64_t ok = 0, waves = 0, touched = 0;
  for (const Run* r : runs) {
    ok += r->outcome.success;
    waves += r->outcome.wave_offs;
    if (!r->outcome.touchdown) continue;
    const auto& t = *r->outcome.touchdown;
    ++touched;
    sink.push_back(t.sink_speed_mps);
    miss.push_back(t.miss_distance_m);
    roll.push_back(std::abs(t.deck_roll_rad) * kDeg);
    pitch.push_back(std::abs(t.deck_pitch_rad) * kDeg);
    land.push_back(r->outcome.time_to_land_s);
  }
  const double n = static_cast<double>(runs.size());
  const auto [low, high] = Wilson(static_cast<double>(ok), n);
  return {
      {"runs", runs.size()},
      {"successes", ok},
      {"success_rate", n > 0 ? static_cast<double>(ok) / n : 0.0},
      {"success_rate_ci95", {low, high}},
      {"touchdowns", touched},
      {"touchdown_speed_mps",
       {{"p50", Num(Quantile(sink, 0.5))},
        {"p99", Num(Quantile(sink, 0.99))},
        {"max", Num(Quantile(sink, 1.0))}}},
      {"miss_distance_m", {{"p50", Num(Quantile(miss, 0.5))}, {"p99", Num(Quantile(miss, 0.99))}}},
      {"deck_roll_deg_p99", Num(Quantile(roll, 0.99))},
      {"deck_pitch_deg_p99", Num(Quantile(pitch, 0.99))},
      {"wave_offs_per_landing", ok > 0 ? Num(static_cast<double>(waves) / ok) : Num(NAN)},
      {"time_to_land_s", {{"p50", Num(Quantile(land, 0.5))}, {"p95", Num(Quantile(land, 0.95))}}}};
}

// sweep.csv: one row per run.
void WriteCsv(const std::string& path, const std::vector<Axis>& axes,
              const std::vector<Variant>& grid, const std::vector<Run>& runs) {
  std::ofstream f(path);
  f << "variant,seed";
  for (const auto& a : axes) f << ',' << a.key;
  f << ",success,failure,touchdown_speed_mps,miss_distance_m,deck_roll_deg,deck_pitch_deg,"
       "deck_heave_rate_mps,roll_deg,pitch_deg,time_to_land_s,descents,wave_offs,"
       "saturated_fraction,thrust_saturated_fraction,wall_s\n";
  f.precision(9);
  for (const Run& r : runs) {
    const auto& o = r.outcome;
    f << r.variant << ',' << r.seed;
    for (const auto& v : grid[r.variant].values) f << ",\"" << v << '"';
    std::string why = o.failure;
    std::replace(why.begin(), why.end(), '"', '\'');
    f << ',' << (o.success ? 1 : 0) << ",\"" << why << '"';
    if (o.touchdown) {
      const auto& t = *o.touchdown;
      f << ',' << t.sink_speed_mps << ',' << t.miss_distance_m << ',' << t.deck_roll_rad * kDeg
        << ',' << t.deck_pitch_rad * kDeg << ',' << t.deck_heave_rate_mps << ','
        << t.roll_rad * kDeg << ',' << t.pitch_rad * kDeg << ',' << o.time_to_land_s;
    } else {
      f << ",,,,,,,,";
    }
    f << ',' << o.descents << ',' << o.wave_offs << ',' << o.saturated_fraction << ','
      << o.thrust_saturated_fraction << ',' << r.wall_s << '\n';
  }
  if (!f) throw std::runtime_error(path + ": cannot write");
}

int RunSweep(const SweepOptions& o) {
  std::vector<std::uint64_t> seeds;
  std::vector<Axis> axes;
  std::vector<Variant> grid;
  try {
    seeds = ParseSeeds(o.seeds);
    for (const auto& s : o.sets) axes.push_back(ParseSet(s));
    grid = MakeGrid(o, axes);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  for (const auto& v : grid) {
    if (v.config.vessel_source.kind != config::VesselSourceConfig::Kind::kSim) {
      spdlog::error("{}: a replay or live scenario has one sea; sweep runs the vessel model",
                    o.config);
      return 2;
    }
  }
  const auto& first = grid.front().config.scenario;
  if (first.waves.seed_given) spdlog::warn("vessel.waves.seed is given: every seed sails one sea");
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    spdlog::error("{}: cannot create the output directory: {}", o.out, ec.message());
    return 1;
  }
  spdlog::info("{} runs: {} variants x {} seeds on {} threads", grid.size() * seeds.size(),
               grid.size(), seeds.size(), o.jobs);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Run> runs = RunAll(o, grid, seeds);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json j = {{"scenario", o.config},
                      {"seeds", o.seeds},
                      {"wall_time_s", wall},
                      {"jobs", o.jobs},
                      {"variants", nlohmann::json::array()}};
  for (std::size_t v = 0; v < grid.size(); ++v) {
    std::vector<const Run*> mine;
    for (const Run& r : runs) {
      if (r.variant == v) mine.push_back(&r);
    }
    nlohmann::json f = Figures(mine);
    f["variant"] = v;
    f["label"] = grid[v].label;
    f["limits"] = LimitsOf(grid[v].config.scenario.landing.limits);
    for (std::size_t i = 0; i < axes.size(); ++i) f["set"][axes[i].key] = grid[v].values[i];
    spdlog::info("{}: {}/{} landed ({:.1f} %), touchdown speed p99 {} m/s", grid[v].label,
                 f["successes"].get<std::int64_t>(), mine.size(),
                 100.0 * f["success_rate"].get<double>(), f["touchdown_speed_mps"]["p99"].dump());
    j["variants"].push_back(f);
  }
  try {
    WriteCsv((std::filesystem::path(o.out) / "sweep.csv").string(), axes, grid, runs);
    io::WriteJsonFile((std::filesystem::path(o.out) / "sweep.json").string(), j);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::info("wrote {}/sweep.csv and sweep.json ({:.1f} s wall)", o.out, wall);
  return o.plot ? Plot(o.out) : 0;
}

}  // namespace

Action AddSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Fly many single-process landings over seeds and a grid of scenario values");
  sub->add_option("scenario", o->config, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--seeds", o->seeds, "A..B: one run per seed (the sea and sensor follow it)")
      ->capture_default_str();
  sub->add_option("--set", o->sets,
                  "KEY=V1,V2,...: a grid axis over a scenario key (docs/scenario.md); repeatable");
  sub->add_option("--jobs", o->jobs, "runs at a time")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1024u));
  sub->add_option("--out", o->out, "directory for sweep.csv, sweep.json and the figures")
      ->capture_default_str();
  sub->add_option("--horizon", o->horizon_s, "override simulation.horizon_s (s)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--settle", o->settle_s, "stop a run this long after its touchdown (s)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("!--no-progress", o->progress, "no progress bar on stderr");
  sub->add_flag("!--no-plot", o->plot, "do not write the figures");
  return [o] { return RunSweep(*o); };
}

}  // namespace shipland::tools
