#include "shipland/monitor/monitor.hpp"

#include <algorithm>
#include <deque>
#include <sstream>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"

namespace shipland::monitor {

namespace topics = shipland::dds::topics;

namespace {

// Arrivals and latencies of one topic within the window.
struct TopicStats {
  std::mutex mutex;
  std::deque<std::pair<std::int64_t, std::int64_t>> samples;  // (receive steady ns, latency ns)
  std::vector<double> fresh_us;  // latencies not yet handed out by Take()
  std::uint64_t received = 0;
  bool cross_host = false;
};

}  // namespace

struct Monitor::Impl {
  std::int64_t started_ns = dds::SteadyNowNs();
  std::vector<std::string> expected;
  double window_s, missing_after_s;
  std::unique_ptr<dds::Participant> participant;
  std::uint16_t own_host = 0;
  std::map<std::string, std::unique_ptr<TopicStats>> stats;
  std::vector<std::shared_ptr<void>> readers;
  std::unique_ptr<dds::Reader<msg::ComponentStatusPubSubType>> status;
  std::mutex status_mutex;
  std::map<std::string, std::pair<std::int64_t, msg::ComponentStatus>> last_status;

  template <typename PubSubType>
  void Watch(const char* topic) {
    auto& st = stats[topic];
    st = std::make_unique<TopicStats>();
    TopicStats* s = st.get();
    const std::uint16_t me = own_host;
    readers.push_back(std::make_shared<dds::Reader<PubSubType>>(
        *participant, topic, topics::kMonitorReaderProfile,
        [s, me](const dds::Received<typename PubSubType::type>& r) {
          const bool local = r.writer_host == me;
          const std::int64_t latency =
              local ? r.receive_steady_ns - r.sample.stamp().publish_steady_ns()
                    : r.receive_system_ns - r.sample.stamp().publish_system_ns();
          std::lock_guard<std::mutex> lock(s->mutex);
          s->samples.emplace_back(r.receive_steady_ns, latency);
          if (s->fresh_us.size() < 100000)
            s->fresh_us.push_back(static_cast<double>(latency) / 1e3);
          ++s->received;
          if (!local) s->cross_host = true;
        }));
  }
};

Monitor::Monitor(int domain, const std::string& qos_file, std::vector<std::string> expected,
                 double window_s, double missing_after_s)
    : impl_(std::make_unique<Impl>()) {
  impl_->expected = std::move(expected);
  impl_->window_s = window_s;
  impl_->missing_after_s = missing_after_s;
  impl_->participant =
      std::make_unique<dds::Participant>(domain, qos_file, topics::kParticipantProfile);
  impl_->own_host = dds::HostIdOf(impl_->participant->get()->guid().guidPrefix);
  impl_->Watch<msg::VesselStatePubSubType>(topics::kVesselState);
  impl_->Watch<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  impl_->Watch<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  impl_->Watch<msg::ControlCommandPubSubType>(topics::kControlCommand);
  impl_->Watch<msg::LandingStatusPubSubType>(topics::kLandingStatus);
  Impl* impl = impl_.get();
  impl_->status = std::make_unique<dds::Reader<msg::ComponentStatusPubSubType>>(
      *impl_->participant, topics::kComponentStatus, topics::kStatusReaderProfile,
      [impl](const dds::Received<msg::ComponentStatus>& r) {
        std::lock_guard<std::mutex> lock(impl->status_mutex);
        impl->last_status[r.sample.component_name().to_string()] = {r.receive_steady_ns, r.sample};
      });
}

Monitor::~Monitor() {
  impl_->readers.clear();
  impl_->status.reset();
}

Snapshot Monitor::Take() {
  Snapshot snap;
  snap.window_s = impl_->window_s;
  const std::int64_t now = dds::SteadyNowNs();
  const std::int64_t horizon = now - static_cast<std::int64_t>(impl_->window_s * 1e9);
  std::map<std::string, TopicView> views;
  for (auto& [topic, st] : impl_->stats) {
    TopicView v;
    v.topic = topic;
    std::vector<std::int64_t> lat;
    {
      std::lock_guard<std::mutex> lock(st->mutex);
      while (!st->samples.empty() && st->samples.front().first < horizon) st->samples.pop_front();
      for (const auto& s : st->samples) lat.push_back(s.second);
      v.received = st->received;
      v.cross_host = st->cross_host;
      v.new_latencies_us.swap(st->fresh_us);
    }
    // Over the window, or over the time since the monitor started if that is shorter.
    const double span =
        std::min(impl_->window_s, static_cast<double>(now - impl_->started_ns) / 1e9);
    v.rate_hz = span > 0 ? static_cast<double>(lat.size()) / span : 0.0;
    if (!lat.empty()) {
      std::sort(lat.begin(), lat.end());
      auto at = [&](double q) { return lat[static_cast<std::size_t>(q * (lat.size() - 1))] / 1e3; };
      v.latency_p50_us = at(0.5);
      v.latency_p99_us = at(0.99);
      v.latency_max_us = lat.back() / 1e3;
    }
    views[topic] = v;
  }
  std::vector<std::string> names = impl_->expected;
  std::lock_guard<std::mutex> lock(impl_->status_mutex);
  for (const auto& [name, _] : impl_->last_status) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  for (const auto& name : names) {
    ComponentView c;
    c.name = name;
    const auto it = impl_->last_status.find(name);
    if (it == impl_->last_status.end()) {
      c.state = "missing";
    } else {
      const msg::ComponentStatus& s = it->second.second;
      c.host = s.host().to_string();
      c.pid = s.pid();
      c.status_age_s = static_cast<double>(now - it->second.first) / 1e9;
      c.state = dds::ComponentStateName(s.state());
      if (s.state() != msg::STOPPED && c.status_age_s > impl_->missing_after_s) c.state = "missing";
      c.samples_published = s.samples_published();
      c.offered_deadline_missed = s.offered_deadline_missed();
      if (c.offered_deadline_missed > 0) snap.any_deadline_missed = true;
      for (const auto& in : s.inputs()) {
        auto& v = views[in.topic().to_string()];
        v.topic = in.topic().to_string();
        v.deadline_missed += in.deadline_missed();
        v.samples_lost += in.samples_lost();
        v.liveliness_changes += in.liveliness_changes();
        if (in.deadline_missed() > 0) snap.any_deadline_missed = true;
      }
    }
    if (c.state == "missing") snap.any_missing = true;
    snap.components.push_back(c);
  }
  for (auto& [_, v] : views) snap.topics.push_back(v);
  return snap;
}

std::string FormatTable(const Snapshot& s, int domain) {
  std::ostringstream o;
  char line[256];
  o << "shipland monitor: domain " << domain << ", window " << s.window_s << " s\n";
  std::snprintf(line, sizeof(line), "%-22s %-16s %8s  %-9s %10s %12s\n", "COMPONENT", "HOST", "PID",
                "STATE", "STATUS AGE", "PUBLISHED");
  o << line;
  for (const auto& c : s.components) {
    std::string age =
        c.status_age_s < 0 ? "never" : std::to_string(c.status_age_s).substr(0, 4) + " s";
    std::snprintf(line, sizeof(line), "%-22s %-16s %8s  %-9s %10s %12llu\n", c.name.c_str(),
                  c.host.empty() ? "-" : c.host.c_str(),
                  c.pid ? std::to_string(c.pid).c_str() : "-",
                  c.state == "missing" ? "MISSING" : c.state.c_str(), age.c_str(),
                  static_cast<unsigned long long>(c.samples_published));
    o << line;
  }
  std::snprintf(line, sizeof(line), "%-32s %9s %10s %10s %10s %-7s %9s %6s %6s\n", "TOPIC",
                "RATE Hz", "p50 us", "p99 us", "max us", "CLOCK", "DEADLINE", "LOST", "LIVE");
  o << line;
  for (const auto& t : s.topics) {
    std::snprintf(line, sizeof(line), "%-32s %9.1f %10.1f %10.1f %10.1f %-7s %9llu %6llu %6llu\n",
                  t.topic.c_str(), t.rate_hz, t.latency_p50_us, t.latency_p99_us, t.latency_max_us,
                  t.cross_host ? "system*" : "steady",
                  static_cast<unsigned long long>(t.deadline_missed),
                  static_cast<unsigned long long>(t.samples_lost),
                  static_cast<unsigned long long>(t.liveliness_changes));
    o << line;
  }
  if (std::any_of(s.topics.begin(), s.topics.end(),
                  [](const TopicView& t) { return t.cross_host; })) {
    o << "* cross-host: latency on the system clock, as good as the hosts' clock synchronisation\n";
  }
  return o.str();
}

nlohmann::json ToJson(const Snapshot& s) {
  nlohmann::json j;
  j["system_time_ns"] = dds::SystemNowNs();
  j["window_s"] = s.window_s;
  j["any_missing"] = s.any_missing;
  j["any_deadline_missed"] = s.any_deadline_missed;
  for (const auto& c : s.components) {
    j["components"].push_back({{"name", c.name},
                               {"host", c.host},
                               {"pid", c.pid},
                               {"state", c.state},
                               {"status_age_s", c.status_age_s},
                               {"samples_published", c.samples_published},
                               {"offered_deadline_missed", c.offered_deadline_missed}});
  }
  for (const auto& t : s.topics) {
    j["topics"].push_back(
        {{"topic", t.topic},
         {"rate_hz", t.rate_hz},
         {"latency_us",
          {{"p50", t.latency_p50_us}, {"p99", t.latency_p99_us}, {"max", t.latency_max_us}}},
         {"clock", t.cross_host ? "system" : "steady"},
         {"cross_host", t.cross_host},
         {"received", t.received},
         {"deadline_missed", t.deadline_missed},
         {"samples_lost", t.samples_lost},
         {"liveliness_changes", t.liveliness_changes}});
  }
  return j;
}

}  // namespace shipland::monitor
