#include "shipland/sim/topology.hpp"

#include <algorithm>
#include <stdexcept>

#include "shipland/sim/role_params.hpp"
#include "shipland/sim/scenario.hpp"
#include "shipland/sim/standby.hpp"

namespace shipland::sim {

const char* ToString(TimingMode mode) {
  return mode == TimingMode::kRealtime ? "realtime" : "lockstep";
}

std::optional<TimingMode> TimingModeFromString(const std::string& text) {
  if (text == "lockstep") return TimingMode::kLockstep;
  if (text == "realtime") return TimingMode::kRealtime;
  return std::nullopt;
}

}  // namespace shipland::sim

namespace shipland::sim::topology {

const std::vector<RoleSpec>& Roles() {
  static const std::vector<RoleSpec> roles = {
      {kVesselMotion, "ship", "the vessel's motion: model (5)-(6) or a recorded stream", true},
      {kQuadrotorPlant, "air", "the quadrotor (1)-(3), standing in for the vehicle", true},
      {kDisturbanceObserver, "air", "the disturbance observer (13)", false, kQuadrotorState},
      {kLandingController, "air", "the backstepping law (16)-(27) with saturation (10)", false,
       kQuadrotorState},
  };
  return roles;
}

const std::vector<TopicSpec>& Topics() {
  static const std::vector<TopicSpec> topics = {
      {kVesselState, "VesselState", kVesselMotion},
      {kQuadrotorState, "QuadrotorState", kQuadrotorPlant},
      {kDisturbanceEstimate, "DisturbanceEstimate", kDisturbanceObserver},
      {kControlCommand, "ControlCommand", kLandingController},
      {kLandingStatus, "LandingStatus", kLandingController},
  };
  return topics;
}

// Step n of each role, in lockstep: the plant makes state n from the command of step n - 1; the
// controller makes command n from the states of step n and the estimate of step n - 1, which it
// completes with its own e2 of step n (the observer's split, docs/modelling.md M12); the
// observer then makes estimate n, with its prediction of step n + 1, from the states and the
// command of step n. A step's critical path is two hops (command -> plant -> state ->
// controller), the observer's hop beside the plant's. The vessel does not depend on the loop:
// it runs up to kVesselLead steps ahead of the commands.
// In realtime the plant and the vessel are paced by their clocks, the controller answers each
// QuadrotorState and the observer steps on each ControlCommand, with the state it answers.
const std::vector<InputSpec>& Inputs() {
  using P = Pick;
  static const std::vector<InputSpec> inputs = {
      {kControlCommand, kVesselMotion, true, false, kVesselLead, P::kNewest, 0,
       "lockstep only, as its clock"},
      {kControlCommand, kQuadrotorPlant, true, true, 1, P::kNewest, 0, "", false, true},
      {kQuadrotorState, kLandingController, true, true, 0, P::kNewestOfBatch, 0, ""},
      {kVesselState, kLandingController, true, true, 0, P::kNewest, 0, ""},
      {kDisturbanceEstimate, kLandingController, true, true, 1, P::kStepBefore, 1000, ""},
      {kQuadrotorState, kDisturbanceObserver, true, true, 0, P::kSameStep, 1000, ""},
      {kVesselState, kDisturbanceObserver, true, true, 0, P::kNewest, 0, ""},
      // The command held over the step a state names is looked up in the history.
      {kControlCommand, kDisturbanceObserver, true, true, 0, P::kEach, 4096, ""},
      // The gear meets the deck (and the airwake follows the ship) of the step before,
      // extrapolated over the step (in realtime the newest): off the critical path, as the
      // vessel runs ahead.
      {kVesselState, kQuadrotorPlant, true, true, 1, P::kNewest, 0,
       "with quadrotor.gear, disturbance.airwake or a wind over_deck", true},
  };
  return inputs;
}

const RoleSpec& Role(const std::string& name) {
  for (const auto& r : Roles()) {
    if (name == r.name) return r;
  }
  throw std::invalid_argument("unknown role '" + name + "'");
}

const TopicSpec& Topic(const std::string& name) {
  for (const auto& t : Topics()) {
    if (name == t.name) return t;
  }
  throw std::invalid_argument("unknown topic '" + name + "'");
}

std::vector<std::string> RoleNames() {
  std::vector<std::string> out;
  for (const auto& r : Roles()) out.emplace_back(r.name);
  return out;
}

std::vector<std::string> StepOrder() {
  std::vector<std::string> order, left = RoleNames();
  while (!left.empty()) {
    const auto before = left.size();
    for (auto it = left.begin(); it != left.end();) {
      bool ready = true;
      for (const auto& in : InputsOf(*it, Mode::kLockstep, nullptr)) {
        const std::string writer = Topic(in.topic).writer;
        const bool done = std::find(order.begin(), order.end(), writer) != order.end();
        if (in.lag == 0 && writer != *it && !done) ready = false;
      }
      if (ready) {
        order.push_back(*it);
        it = left.erase(it);
      } else {
        ++it;
      }
    }
    if (left.size() == before)
      throw std::logic_error("the topology's same-step inputs form a cycle");
  }
  return order;
}

namespace {
bool In(const InputSpec& i, Mode mode, const Scenario* s) {
  return Reads(i, mode, s);
}
// "shipland/vessel_state" -> "VesselState", as the README names topics by type.
std::string TypeOf(const char* topic) {
  return Topic(topic).type;
}
}  // namespace

bool Reads(const InputSpec& i, Mode mode, const Scenario* s) {
  if (i.ship_only && s != nullptr && !s->gear.on && !AirFollowsShip(s->wind, s->airwake)) {
    return false;
  }
  return mode == Mode::kLockstep ? i.lockstep : i.realtime;
}

std::vector<InputSpec> InputsOf(const std::string& role, Mode mode, const Scenario* s) {
  Role(role);
  std::vector<InputSpec> out;
  for (const auto& i : Inputs()) {
    if (role == i.reader && In(i, mode, s)) out.push_back(i);
  }
  return out;
}

std::vector<TopicSpec> OutputsOf(const std::string& role) {
  Role(role);
  std::vector<TopicSpec> out;
  for (const auto& t : Topics()) {
    if (role == t.writer) out.push_back(t);
  }
  return out;
}

int ReaderCount(const std::string& topic, Mode mode, const Scenario* s,
                const StandbySettings* standby) {
  Topic(topic);
  int n = 0;
  for (const auto& i : Inputs()) {
    if (topic == i.topic && In(i, mode, s))
      n += standby != nullptr && standby->Has(i.reader) ? 2 : 1;
  }
  return n;
}

const InputSpec* FindInput(const std::string& role, const std::string& topic, Mode mode,
                           const Scenario* s) {
  for (const auto& i : Inputs()) {
    if (role == i.reader && topic == i.topic && In(i, mode, s)) return &i;
  }
  return nullptr;
}

std::string CarrierOf(const std::string& table_topic) {
  if (table_topic == kVesselTruth) return kVesselState;
  if (table_topic == kQuadrotorTruth) return kQuadrotorState;
  return table_topic;
}

std::string WriterOf(const std::string& topic) {
  for (const auto& t : Topics()) {
    const std::string name = t.name;
    if (topic.size() >= name.size() &&
        topic.compare(topic.size() - name.size(), name.size(), name) == 0) {
      return t.writer;
    }
  }
  return "";
}

std::string InstanceName(const std::string& component, int instance) {
  return instance == 0 ? component : component + kStandbySuffix;
}

std::pair<std::string, int> SplitInstanceName(const std::string& name) {
  const std::string suffix = kStandbySuffix;
  if (name.size() > suffix.size() &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return {name.substr(0, name.size() - suffix.size()), 1};
  }
  return {name, 0};
}

double DeadlineS(const Scenario& s, const std::string& topic) {
  const double step_s = StepDeadlineS(s.failsafe, s.sim.control_dt_s);
  if (topic != kLandingStatus || s.status_rate_hz <= 0.0) return step_s;
  return std::max(step_s, StepDeadlineS(s.failsafe, 1.0 / s.status_rate_hz));
}

std::string ProcessTableMarkdown() {
  std::string out;
  for (const auto& r : Roles()) {
    std::string reads, writes;
    for (const auto& i : Inputs()) {
      if (r.name != std::string(i.reader)) continue;
      if (!reads.empty()) reads += ", ";
      reads += "`" + TypeOf(i.topic) + "`";
      if (i.note[0] != '\0') reads += std::string(" (") + i.note + ")";
    }
    for (const auto& t : OutputsOf(r.name)) {
      if (!writes.empty()) writes += ", ";
      writes += std::string("`") + t.type + "`";
    }
    out += std::string("| `") + r.name + "` | " + reads + " | " + writes + " |\n";
  }
  return out;
}

}  // namespace shipland::sim::topology
