#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <stdexcept>

#include "shipland/monitor/monitor.hpp"

namespace shipland::monitor {

namespace {
double StateValue(const std::string& s) {
  if (s == "starting") return 0;
  if (s == "running") return 1;
  if (s == "degraded") return 2;
  if (s == "stopped") return 3;
  return -1;  // missing
}
}  // namespace

struct MetricsExporter::Impl {
  std::unique_ptr<prometheus::Exposer> exposer;
  std::shared_ptr<prometheus::Registry> registry = std::make_shared<prometheus::Registry>();
  prometheus::Family<prometheus::Gauge>& up =
      prometheus::BuildGauge()
          .Name("shipland_component_up")
          .Help("1 while the component reports ComponentStatus")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& state =
      prometheus::BuildGauge()
          .Name("shipland_component_state")
          .Help("0 starting, 1 running, 2 degraded, 3 stopped, -1 missing")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& status_age =
      prometheus::BuildGauge()
          .Name("shipland_component_status_age_seconds")
          .Help("since the last ComponentStatus")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& offered =
      prometheus::BuildGauge()
          .Name("shipland_component_offered_deadline_missed")
          .Help("offered deadline misses, total")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& rate =
      prometheus::BuildGauge()
          .Name("shipland_topic_rate_hz")
          .Help("samples per second over the monitor's window")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& deadline =
      prometheus::BuildGauge()
          .Name("shipland_topic_deadline_missed")
          .Help("requested deadline misses, total over the topic's readers")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& lost =
      prometheus::BuildGauge()
          .Name("shipland_topic_samples_lost")
          .Help("samples lost, total over the topic's readers")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& live =
      prometheus::BuildGauge()
          .Name("shipland_topic_liveliness_changes")
          .Help("liveliness changes, total over the topic's readers")
          .Register(*registry);
  prometheus::Family<prometheus::Histogram>& latency =
      prometheus::BuildHistogram()
          .Name("shipland_topic_latency_microseconds")
          .Help(
              "publish to receive, per sample (steady clock on one host, system clock across "
              "hosts)")
          .Register(*registry);
};

MetricsExporter::MetricsExporter(const std::string& bind, int port)
    : impl_(std::make_unique<Impl>()) {
  try {
    impl_->exposer = std::make_unique<prometheus::Exposer>(bind + ":" + std::to_string(port));
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot serve metrics on " + bind + ":" + std::to_string(port) + ": " +
                             e.what());
  }
  impl_->exposer->RegisterCollectable(impl_->registry);
}

MetricsExporter::~MetricsExporter() = default;

void MetricsExporter::Update(const Snapshot& s) {
  static const prometheus::Histogram::BucketBoundaries kBuckets = {
      25, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000, 100000};
  for (const auto& c : s.components) {
    const prometheus::Labels l{{"component", c.name}};
    impl_->up.Add(l).Set(c.state == "missing" ? 0 : 1);
    impl_->state.Add(l).Set(StateValue(c.state));
    impl_->status_age.Add(l).Set(c.status_age_s);
    impl_->offered.Add(l).Set(static_cast<double>(c.offered_deadline_missed));
  }
  for (const auto& t : s.topics) {
    const prometheus::Labels l{{"topic", t.topic}};
    impl_->rate.Add(l).Set(t.rate_hz);
    impl_->deadline.Add(l).Set(static_cast<double>(t.deadline_missed));
    impl_->lost.Add(l).Set(static_cast<double>(t.samples_lost));
    impl_->live.Add(l).Set(static_cast<double>(t.liveliness_changes));
    auto& h = impl_->latency.Add(
        {{"topic", t.topic}, {"clock", t.cross_host ? "system" : "steady"}}, kBuckets);
    for (double us : t.new_latencies_us) h.Observe(us);
  }
}

}  // namespace shipland::monitor
