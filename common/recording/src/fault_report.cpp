#include "shipland/recording/fault_report.hpp"

#include "shipland/recording/failovers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "shipland/dds/endpoints_common.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::recording {

namespace {

struct StatusAt {
  double t_s;
  int mode;
};

// The heave at simulated time t, linear between the recorded samples (the deck the vessel
// had there, also across a gap of a frozen vessel_motion, which integrates on without
// publishing).
double HeaveAt(const std::map<double, double>& z2, double t) {
  if (z2.empty()) return std::numeric_limits<double>::quiet_NaN();
  auto hi = z2.lower_bound(t);
  if (hi == z2.end()) return std::prev(hi)->second;
  if (hi == z2.begin() || hi->first == t) return hi->second;
  auto lo = std::prev(hi);
  const double w = (t - lo->first) / (hi->first - lo->first);
  return lo->second + w * (hi->second - lo->second);
}

// What the faults are measured against: the modes on the plant's steps, the vessel's lead, the
// deck, the run's end.
struct Run {
  std::vector<StatusAt> modes;
  double lead_s = 0.0;  // how far the vessel's steps run ahead of the plant's (median)
  std::map<double, double> z2;
  double run_end = 0.0;
  double dt_s = 0.001;  // the control period
};

Run ReadRun(const RecordingReader& rec, const std::map<std::int64_t, msg::QuadrotorState>& states) {
  Run run;
  std::vector<double> vessel_lead;
  const double dt = rec.Scenario().scenario.sim.control_dt_s;
  run.dt_s = dt;
  for (const auto& [k, s] : rec.Samples<msg::LandingStatus>()) {
    run.modes.push_back({s.stamp().sim_time_s(), s.flight_mode()});
    if (s.flight_mode() == 0 && s.vessel_seq() < (std::uint64_t{1} << 62)) {
      vessel_lead.push_back((static_cast<double>(s.vessel_seq()) - static_cast<double>(k)) * dt);
    }
  }
  // In realtime the vessel and the plant pace their steps from their own starts: the modes are
  // on the plant's steps (the states the commands answer), a fault of VesselState on the
  // vessel's, shifted by the median lead.
  if (!vessel_lead.empty()) {
    std::nth_element(vessel_lead.begin(), vessel_lead.begin() + vessel_lead.size() / 2,
                     vessel_lead.end());
    run.lead_s = vessel_lead[vessel_lead.size() / 2];
  }
  for (const auto& [k, v] : rec.Samples<msg::VesselState>())
    run.z2[v.stamp().sim_time_s()] = v.z2_m();
  // The run's end: its last state (the controller may have died before).
  run.run_end = run.modes.empty() ? 0.0 : run.modes.back().t_s;
  if (!states.empty()) {
    run.run_end = std::max(run.run_end, states.rbegin()->second.stamp().sim_time_s());
  }
  return run;
}

// The modes from a fault's beginning until TRACKING holds again after its end (or limit):
// transitions, detection and recovery times, time per mode; and over the states of that window,
// the vehicle's own hold and the lowest clearance above the deck.
void AddEffects(const Run& run, const std::map<std::int64_t, msg::QuadrotorState>& states,
                double begin, double end, double limit, nlohmann::json& j) {
  nlohmann::json transitions = nlohmann::json::array();
  double in_mode[4] = {0, 0, 0, 0};
  double detect = -1.0, recovered = -1.0, lowest = std::numeric_limits<double>::infinity();
  int mode = 0;
  double prev_t = begin;
  for (const auto& m : run.modes) {
    if (m.t_s < begin) {
      mode = m.mode;
      continue;
    }
    if (m.t_s > limit) break;
    in_mode[std::clamp(mode, 0, 3)] += m.t_s - prev_t;
    prev_t = m.t_s;
    if (m.mode != mode) {
      transitions.push_back({{"t_s", m.t_s},
                             {"from", sim::ToString(static_cast<sim::FlightMode>(mode))},
                             {"to", sim::ToString(static_cast<sim::FlightMode>(m.mode))}});
      if (detect < 0 && m.mode != 0) detect = m.t_s - begin;
      mode = m.mode;
    }
    if (mode == 0 && detect >= 0 && m.t_s >= end) {
      recovered = m.t_s - end;
      break;
    }
  }
  const double window_end = recovered >= 0 ? end + recovered : limit;
  bool hold_seen = false;
  double hold_after = -1.0;
  std::int64_t hold_steps = 0;
  for (const auto& [k, q] : states) {
    const double t = q.stamp().sim_time_s();
    if (t < begin || t > limit) continue;
    if (q.autopilot_hold()) {
      ++hold_steps;
      if (!hold_seen) hold_after = t - begin;
      hold_seen = true;
    }
    if (t > window_end) continue;
    const double clearance = q.p_E_m()[2] - HeaveAt(run.z2, t);
    if (std::isfinite(clearance)) lowest = std::min(lowest, clearance);
  }
  j["transitions"] = transitions;
  j["detect_s"] = detect >= 0 ? nlohmann::json(detect) : nlohmann::json();
  j["recover_s"] = recovered >= 0 ? nlohmann::json(recovered) : nlohmann::json();
  j["time_in_mode_s"] = {{"TRACKING", in_mode[0]},
                         {"NO_ESTIMATE", in_mode[1]},
                         {"HOLD_CLEAR", in_mode[2]},
                         {"ABORT", in_mode[3]}};
  j["lowest_clearance_m"] = std::isfinite(lowest) ? nlohmann::json(lowest) : nlohmann::json();
  j["autopilot_hold_after_s"] = hold_seen ? nlohmann::json(hold_after) : nlohmann::json();
  j["autopilot_hold_steps"] = hold_steps;
}

// Refusals: each component's last status per input, summed per reason.
nlohmann::json Refused(const RecordingReader& rec) {
  std::map<std::string, nlohmann::json> last;
  for (const auto& s : rec.ComponentStatuses()) last[s.component] = s.inputs;
  nlohmann::json refused = nlohmann::json::object();
  for (const auto& [component, inputs] : last) {
    for (const auto& in : inputs) {
      if (!in.contains("refused")) continue;
      nlohmann::json per = nlohmann::json::object();
      std::uint64_t total = 0;
      for (int r = 0; r < dds::kRefusalReasons && r < static_cast<int>(in["refused"].size()); ++r) {
        const auto n = in["refused"][r].get<std::uint64_t>();
        total += n;
        if (n > 0) per[dds::ToString(static_cast<dds::Refusal>(r))] = n;
      }
      if (total == 0) continue;
      per["last"] = in.value("last_refusal", "");
      refused[component][in["topic"].get<std::string>()] = per;
    }
  }
  return refused;
}

// Every restarted process that rejoined (standby.restart): its statuses' figures rejoin_steps
// (from the state it took to its first output) and rejoin_ms (from its start), once per process.
nlohmann::json Rejoins(const RecordingReader& rec) {
  nlohmann::json out = nlohmann::json::array();
  std::set<std::pair<std::string, std::int64_t>> seen;
  for (const auto& s : rec.ComponentStatuses()) {
    const auto steps = s.figures.find("rejoin_steps");
    const auto ms = s.figures.find("rejoin_ms");
    if (steps == s.figures.end() || ms == s.figures.end()) continue;
    if (!seen.insert({s.component, s.pid}).second) continue;
    out.push_back({{"process", s.component},
                   {"pid", s.pid},
                   {"host", s.host},
                   {"rejoin_steps", std::llround(steps->second)},
                   {"rejoin_ms", ms->second}});
  }
  return out;
}

}  // namespace

nlohmann::json FaultReport(const std::string& path) {
  const RecordingReader rec(path);
  const auto states = rec.Samples<msg::QuadrotorState>();
  const Run run = ReadRun(rec, states);
  // Each fault: its first event (applied) and its end (SIGCONT, "ends"), by index.
  struct Span {
    FaultRow first;
    double begin_s = 0.0, end_s = -1.0;
  };
  std::map<std::int64_t, Span> spans;
  for (const auto& e : rec.FaultEvents()) {
    auto [it, added] = spans.try_emplace(e.index);
    if (added) {
      it->second.first = e;
      it->second.begin_s = e.run_time_s;
    } else {
      it->second.end_s = e.run_time_s;
    }
  }
  // A topic fault acts on the samples of its scheduled times (the writer applies it); the
  // launch's announcement of it is on the launch's clock, a few ms off.
  auto shift_of = [&](const FaultRow& f) {
    const bool on_topic = f.Kind() && config::ActsOnSamples(*f.Kind());
    return on_topic && f.topic == sim::topology::kVesselState ? run.lead_s : 0.0;
  };
  auto begin_of = [&](const Span& span) {
    const FaultRow& f = span.first;
    const bool on_topic = f.Kind() && config::ActsOnSamples(*f.Kind());
    return on_topic ? f.at_s - shift_of(f) : span.begin_s;
  };
  // Each fault's window ends where the next one begins: what follows is the next one's doing.
  std::vector<double> begins;
  for (const auto& [index, span] : spans) begins.push_back(begin_of(span));
  std::sort(begins.begin(), begins.end());
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& [index, span] : spans) {
    const FaultRow& f = span.first;
    const bool on_topic = f.Kind() && config::ActsOnSamples(*f.Kind());
    const double begin = begin_of(span);
    const double end =
        on_topic ? f.at_s + f.duration_s - shift_of(f) : (span.end_s >= 0 ? span.end_s : begin);
    const auto later = std::upper_bound(begins.begin(), begins.end(), begin);
    const double limit = later == begins.end() ? run.run_end : std::max(*later, end);
    nlohmann::json j = {{"index", index},
                        {"kind", f.kind},
                        {"target", f.target},
                        {"topic", f.topic},
                        {"field", f.field},
                        {"at_s", f.at_s},
                        {"duration_s", f.duration_s},
                        {"applied_at_s", begin},
                        {"ended_at_s", end},
                        {"detail", f.detail}};
    AddEffects(run, states, begin, end, limit, j);
    faults.push_back(j);
  }
  return {{"faults", faults},
          {"refused", Refused(rec)},
          {"failovers", Failovers(rec, run.dt_s)},
          {"rejoins", Rejoins(rec)},
          {"vessel_lead_s", run.lead_s}};
}

std::string FaultReportText(const nlohmann::json& report) {
  std::string out;
  auto num = [](const nlohmann::json& v, const char* unit) {
    return v.is_null() ? std::string("never") : fmt::format("{:.3f} {}", v.get<double>(), unit);
  };
  for (const auto& f : report["faults"]) {
    std::string modes;
    for (const auto& t : f["transitions"]) {
      modes += fmt::format(" {}@{:.3f}", t["to"].get<std::string>(), t["t_s"].get<double>());
    }
    const std::string who = f["target"].get<std::string>() + f["topic"].get<std::string>();
    out += fmt::format(
        "fault {} {} {} at {:.3f} s: detected after {}, recovered {} after its end; modes:{}; "
        "lowest clearance {}; autopilot hold after {} ({} steps)\n",
        f["index"].get<int>(), f["kind"].get<std::string>(), who, f["applied_at_s"].get<double>(),
        num(f["detect_s"], "s"), num(f["recover_s"], "s"), modes.empty() ? " none" : modes,
        num(f["lowest_clearance_m"], "m"), num(f["autopilot_hold_after_s"], "s"),
        f["autopilot_hold_steps"].get<std::int64_t>());
  }
  for (const auto& f : report.value("failovers", nlohmann::json::array())) {
    out += fmt::format(
        "failover of {} at t = {:.3f} s ({}): {} -> {}, readers switched at steps {} .. {}, {} "
        "step(s) without a valid sample\n",
        f["component"].get<std::string>(), f["t_s"].get<double>(),
        f.value("cause", std::string("cause not recorded")), f["from"].get<std::string>(),
        f["to"].get<std::string>(), f["switched_at_step"].get<std::int64_t>(),
        f["last_reader_switched_at_step"].get<std::int64_t>(),
        f["steps_without_valid_sample"].get<std::int64_t>());
  }
  for (const auto& r : report.value("rejoins", nlohmann::json::array())) {
    out += fmt::format(
        "{} (pid {}) rejoined as the standby: hot {} step(s) after the state it took, "
        "{:.0f} ms after it started\n",
        r["process"].get<std::string>(), r["pid"].get<std::int64_t>(),
        r["rejoin_steps"].get<std::int64_t>(), r["rejoin_ms"].get<double>());
  }
  for (const auto& [component, topics] : report["refused"].items()) {
    for (const auto& [topic, per] : topics.items()) {
      std::string reasons;
      for (const auto& [reason, n] : per.items()) {
        if (reason != "last") reasons += fmt::format(" {}={}", reason, n.get<std::uint64_t>());
      }
      out += fmt::format("{} refused on {}:{} (last: {})\n", component, topic, reasons,
                         per["last"].get<std::string>());
    }
  }
  return out;
}

}  // namespace shipland::recording
