#include "shipland/monitor/monitor.hpp"
#include "shipland/monitor/run_figures.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/topology.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"

namespace shipland::monitor {

const char* ToString(State s) {
  switch (s) {
    case State::kStarting:
      return "starting";
    case State::kRunning:
      return "running";
    case State::kDegraded:
      return "degraded";
    case State::kStopped:
      return "stopped";
    case State::kMissing:
      return "missing";
  }
  return "missing";
}

State StateOf(msg::ComponentState s) {
  switch (s) {
    case msg::STARTING:
      return State::kStarting;
    case msg::RUNNING:
      return State::kRunning;
    case msg::DEGRADED:
      return State::kDegraded;
    case msg::STOPPED:
      return State::kStopped;
  }
  return State::kMissing;
}

namespace topics = shipland::dds::topics;

namespace {

struct Entry {
  std::int64_t receive_steady_ns;
  std::uint64_t id;  // arrival order, for what is new since the previous Take()
  msg::ComponentStatus status;
};

template <typename Array>
void AddCounts(std::array<std::uint64_t, dds::kLatencyBuckets>& sum, const Array& counts) {
  for (int i = 0; i < dds::kLatencyBuckets; ++i) sum[i] += counts[i];
}

dds::LatencyCounts Narrow(const std::array<std::uint64_t, dds::kLatencyBuckets>& wide) {
  dds::LatencyCounts out{};
  for (int i = 0; i < dds::kLatencyBuckets; ++i) {
    out[i] = static_cast<std::uint32_t>(std::min<std::uint64_t>(wide[i], UINT32_MAX));
  }
  return out;
}

}  // namespace

struct StatusAggregator::Impl {
  std::vector<std::string> expected;
  double window_s, missing_after_s;
  std::mutex mutex;
  std::uint64_t next_id = 0, exported_up_to = 0;
  std::map<std::string, std::deque<Entry>> history;  // per component, oldest first
  std::map<std::string, std::pair<std::uint64_t, std::string>> impostors;  // count, latest
};

StatusAggregator::StatusAggregator(std::vector<std::string> expected, double window_s,
                                   double missing_after_s)
    : impl_(std::make_unique<Impl>()) {
  impl_->expected = std::move(expected);
  impl_->window_s = window_s;
  impl_->missing_after_s = missing_after_s;
}

StatusAggregator::~StatusAggregator() = default;

void StatusAggregator::Add(const msg::ComponentStatus& status, std::int64_t receive_steady_ns) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const std::string name =
      sim::topology::InstanceName(status.component_name().to_string(), status.instance());
  auto& h = impl_->history[name];
  const auto same = [&](const msg::ComponentStatus& a) {
    return a.pid() == status.pid() && a.host() == status.host();
  };
  if (!h.empty() && !same(h.back().status)) {
    // Another process under this name: a restart once the one heard is stopped or silent
    // (its counters restart); while it is alive, an impostor, refused.
    const auto& last = h.back();
    const bool gone = last.status.state() == msg::STOPPED ||
                      static_cast<double>(receive_steady_ns - last.receive_steady_ns) / 1e9 >
                          impl_->missing_after_s;
    if (!gone) {
      auto& imp = impl_->impostors[name];
      ++imp.first;
      imp.second = "pid " + std::to_string(status.pid()) + " on host " + status.host().to_string();
      return;
    }
    h.clear();
  }
  h.push_back(Entry{receive_steady_ns, ++impl_->next_id, status});
}

struct Monitor::Impl {
  Impl(std::vector<std::string> expected, double window_s, double missing_after_s)
      : aggregator(std::move(expected), window_s, missing_after_s) {}
  StatusAggregator aggregator;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Reader<msg::ComponentStatusPubSubType>> status;
};

Monitor::Monitor(int domain, const std::string& qos_file, std::vector<std::string> expected,
                 double window_s, double missing_after_s)
    : impl_(std::make_unique<Impl>(std::move(expected), window_s, missing_after_s)) {
  impl_->participant =
      std::make_unique<dds::Participant>(domain, qos_file, topics::kParticipantProfile);
  StatusAggregator* aggregator = &impl_->aggregator;
  impl_->status = std::make_unique<dds::Reader<msg::ComponentStatusPubSubType>>(
      *impl_->participant, topics::kComponentStatus, topics::kStatusReaderProfile,
      [aggregator](const dds::Received<msg::ComponentStatus>& r) {
        aggregator->Add(r.sample, r.receive_steady_ns);
      });
}

Monitor::~Monitor() {
  impl_->status.reset();
}

Snapshot Monitor::Take() {
  return impl_->aggregator.Take(dds::SteadyNowNs());
}

void AssignRoles(Snapshot& snap) {
  namespace topo = sim::topology;
  // Only consumers that are running count: a dead one's last status says what it used then.
  // The recorder is no consumer here: it chooses on a rule of its own (dds::StandbyRule).
  std::set<std::string> live;
  for (const auto& c : snap.components) {
    if (c.state != State::kMissing && c.state != State::kStopped) live.insert(c.name);
  }
  auto counts = [&](const InputView& in) {
    return in.source_instance >= 0 && live.count(in.consumer) != 0 &&
           in.consumer != topo::kRecorder;
  };
  // What the running consumer uses of the writer's topics, or -1.
  auto used_by = [&](const std::string& consumer, const std::string& writer) {
    for (const auto& in : snap.inputs) {
      if (counts(in) && in.consumer == consumer && topo::WriterOf(in.topic) == writer) {
        return in.source_instance;
      }
    }
    return -1;
  };
  std::map<std::string, std::map<int, int>> votes;  // component: instance used -> consumers
  for (const auto& in : snap.inputs) {
    const std::string writer = topo::WriterOf(in.topic);
    if (counts(in) && !writer.empty()) ++votes[writer][in.source_instance];
  }
  auto majority = [&](const std::string& component) {
    int active = 0, most = 0;
    for (const auto& [instance, n] : votes[component]) {
      if (n > most) active = instance, most = n;
    }
    return active;
  };
  // The instance that flies: the commands the plant uses; of the others' topics, what the
  // controller that flies uses; else what most running consumers use.
  std::map<std::string, int> active;
  const int controller = used_by(topo::kQuadrotorPlant, topo::kLandingController);
  active[topo::kLandingController] =
      controller >= 0 ? controller : majority(topo::kLandingController);
  const std::string flying =
      topo::InstanceName(topo::kLandingController, active[topo::kLandingController]);
  for (const char* c : {topo::kDisturbanceObserver, topo::kVesselMotion}) {
    const int used = used_by(flying, c);
    active[c] = used >= 0 ? used : majority(c);
  }
  std::set<std::string> with_standby;
  for (const auto& c : snap.components) {
    if (c.instance == 1) with_standby.insert(topo::SplitInstanceName(c.name).first);
  }
  for (auto& c : snap.components) {
    const std::string component = topo::SplitInstanceName(c.name).first;
    if (with_standby.count(component) == 0) continue;
    c.role = c.instance == active[component] ? "active" : "standby";
  }
}

namespace {

// Input k of a component's newest status, with its latency and age over the window's statuses
// (and the counts of those not yet exported) and its rate over the window's span.
InputView InputOf(const std::deque<Entry>& h, std::size_t k, const std::string& name,
                  std::uint64_t exported, double span_s) {
  const msg::ComponentStatus& s = h.back().status;
  const msg::ComponentStatus& oldest = h.front().status;
  const msg::InputStatus& in = s.inputs()[k];
  InputView v;
  v.topic = in.topic().to_string();
  v.consumer = name;
  v.received = in.received();
  v.used = in.used();
  v.deadline_missed = in.deadline_missed();
  v.samples_lost = in.samples_lost();
  v.liveliness_changes = in.liveliness_changes();
  for (int r = 0; r < dds::kRefusalReasons; ++r) {
    v.refused[r] = in.refused()[r];
    v.refused_total += in.refused()[r];
  }
  v.last_refusal = in.last_refusal().to_string();
  v.source_instance = in.source_instance();
  v.failovers = in.failovers();
  v.last_failover_seq = in.last_failover_seq();
  v.last_failover_from_seq = in.last_failover_from_seq();
  v.clocks_synchronised = s.clocks_synchronised();
  // Each status's histograms cover the period before it: the oldest one's lies before the
  // window, unless it is the only one.
  std::array<std::uint64_t, dds::kLatencyBuckets> latency{}, age{};
  for (std::size_t e = h.size() > 1 ? 1 : 0; e < h.size(); ++e) {
    const auto& inputs = h[e].status.inputs();
    if (k >= inputs.size() || inputs[k].topic() != in.topic()) continue;
    const msg::InputStatus& i = inputs[k];
    AddCounts(latency, i.latency_hist());
    AddCounts(age, i.age_hist());
    v.latency_max_us = std::max(v.latency_max_us, i.latency_max_us());
    v.age_max_us = std::max(v.age_max_us, i.age_max_us());
    v.latency_cross_host = v.latency_cross_host || i.latency_cross_host();
    v.age_cross_host = v.age_cross_host || i.age_cross_host();
  }
  for (const auto& e : h) {
    if (e.id <= exported) continue;
    const auto& inputs = e.status.inputs();
    if (k < inputs.size() && inputs[k].topic() == in.topic()) {
      AddCounts(v.new_latency_counts, inputs[k].latency_hist());
    }
  }
  const dds::LatencyCounts lat = Narrow(latency), ag = Narrow(age);
  for (const auto n : lat) v.latency_measured = v.latency_measured || n > 0;
  v.latency_p50_us = dds::LatencyQuantileUs(lat, 0.5, v.latency_max_us);
  v.latency_p99_us = dds::LatencyQuantileUs(lat, 0.99, v.latency_max_us);
  v.age_p50_us = dds::LatencyQuantileUs(ag, 0.5, v.age_max_us);
  v.age_p99_us = dds::LatencyQuantileUs(ag, 0.99, v.age_max_us);
  if (span_s > 0 && k < oldest.inputs().size() && oldest.inputs()[k].topic() == in.topic()) {
    v.rate_hz = static_cast<double>(in.received() - oldest.inputs()[k].received()) / span_s;
  }
  return v;
}

}  // namespace

Snapshot StatusAggregator::Take(std::int64_t now, bool consume_new) {
  Snapshot snap;
  snap.window_s = impl_->window_s;
  const std::int64_t horizon = now - static_cast<std::int64_t>(impl_->window_s * 1e9);
  std::vector<std::string> names = impl_->expected;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [name, _] : impl_->history) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  const std::uint64_t exported = impl_->exported_up_to;
  if (consume_new) impl_->exported_up_to = impl_->next_id;
  for (const auto& name : names) {
    ComponentView c;
    c.name = name;
    c.instance = sim::topology::SplitInstanceName(name).second;
    const auto it = impl_->history.find(name);
    if (it == impl_->history.end() || it->second.empty()) {
      c.state = State::kMissing;
      snap.any_missing = true;
      snap.components.push_back(c);
      continue;
    }
    auto& h = it->second;
    // Keep the window, and always the newest status.
    while (h.size() > 1 && h.front().receive_steady_ns < horizon) h.pop_front();
    const msg::ComponentStatus& s = h.back().status;
    c.host = s.host().to_string();
    c.pid = s.pid();
    // A status that arrived after `now` was read (the listener thread runs meanwhile) is fresh,
    // not "never heard" (a negative age): a loaded two-host run once failed on that.
    c.status_age_s = std::max(0.0, static_cast<double>(now - h.back().receive_steady_ns) / 1e9);
    c.state = StateOf(s.state());
    if (s.state() != msg::STOPPED && c.status_age_s > impl_->missing_after_s) {
      c.state = State::kMissing;
    }
    c.samples_published = s.samples_published();
    c.offered_deadline_missed = s.offered_deadline_missed();
    if (c.offered_deadline_missed > 0) snap.any_deadline_missed = true;
    if (c.state == State::kMissing) snap.any_missing = true;
    const msg::ComponentStatus& oldest = h.front().status;
    const double span_s =
        static_cast<double>(s.publish_system_ns() - oldest.publish_system_ns()) / 1e9;
    c.cpu_time_s = s.cpu_time_s();
    if (span_s > 0) {
      c.cpu_percent = CpuPercent(oldest.cpu_time_s(), oldest.publish_system_ns(), s.cpu_time_s(),
                                 s.publish_system_ns());
    }
    c.scenario_digest = s.scenario_digest().to_string();
    for (const auto& f : s.figures()) c.figures[f.name().to_string()] = f.value();
    if (const auto imp = impl_->impostors.find(c.name); imp != impl_->impostors.end()) {
      c.impostor_statuses = imp->second.first;
      c.impostor = imp->second.second;
    }
    snap.components.push_back(c);

    for (std::size_t k = 0; k < s.inputs().size(); ++k) {
      snap.inputs.push_back(InputOf(h, k, name, exported, span_s));
      if (s.inputs()[k].deadline_missed() > 0) snap.any_deadline_missed = true;
    }
  }
  AssignRoles(snap);
  std::set<std::string> digests;
  for (const auto& c : snap.components) {
    if (!c.scenario_digest.empty()) digests.insert(c.scenario_digest);
  }
  snap.scenarios_differ = digests.size() > 1;
  std::sort(snap.inputs.begin(), snap.inputs.end(), [](const InputView& a, const InputView& b) {
    return std::tie(a.topic, a.consumer) < std::tie(b.topic, b.consumer);
  });
  return snap;
}

}  // namespace shipland::monitor
