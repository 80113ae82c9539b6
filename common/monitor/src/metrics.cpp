#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <stdexcept>
#include <vector>

#include "shipland/monitor/monitor.hpp"

namespace shipland::monitor {

namespace {
// The gauge's values: 0 starting, 1 running, 2 degraded, 3 stopped, -1 missing.
double StateValue(State s) {
  return s == State::kMissing ? -1.0 : static_cast<double>(static_cast<int>(s));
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
  prometheus::Family<prometheus::Gauge>& cpu =
      prometheus::BuildGauge()
          .Name("shipland_component_cpu_percent")
          .Help("CPU time of the process as a percentage of one core, over the monitor's window")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& rate =
      prometheus::BuildGauge()
          .Name("shipland_input_rate_hz")
          .Help("samples per second the consumer received, over the monitor's window")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& deadline =
      prometheus::BuildGauge()
          .Name("shipland_input_deadline_missed")
          .Help("requested deadline misses of the consumer's reader, total")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& lost =
      prometheus::BuildGauge()
          .Name("shipland_input_samples_lost")
          .Help("samples lost by the consumer's reader, total")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& refused =
      prometheus::BuildGauge()
          .Name("shipland_input_refused_total")
          .Help("samples the consumer's reader refused (dds/validation.hpp), per reason, total")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& live =
      prometheus::BuildGauge()
          .Name("shipland_input_liveliness_changes")
          .Help("liveliness changes seen by the consumer's reader, total")
          .Register(*registry);
  prometheus::Family<prometheus::Histogram>& latency =
      prometheus::BuildHistogram()
          .Name("shipland_input_latency_microseconds")
          .Help(
              "publish to receive, per sample (steady clock on one host, system clock across "
              "hosts; the sum is estimated from bucket centres)")
          .Register(*registry);
  prometheus::Family<prometheus::Gauge>& age_p99 =
      prometheus::BuildGauge()
          .Name("shipland_input_age_at_use_p99_microseconds")
          .Help("age of the samples when the consumer used them, p99 over the monitor's window")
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

namespace {
// Prometheus buckets: every third-or-fourth of the histogram's own bounds, 1, 2, 5, 10, ... us
// to 10 s (10^(k/10) for k = 0, 3, 7, 10, ...: 1.995 and 5.012 rather than 2 and 5).
std::vector<int> PrometheusBounds() {
  std::vector<int> b;  // indices of dds buckets whose upper bound ends a Prometheus bucket
  for (int i = 0; i < dds::kLatencyBuckets - 1; ++i) {
    if (i % 10 == 0 || i % 10 == 3 || i % 10 == 7) b.push_back(i);
  }
  return b;
}
}  // namespace

void MetricsExporter::Update(const Snapshot& s) {
  static const std::vector<int> kBounds = PrometheusBounds();
  static const prometheus::Histogram::BucketBoundaries kBuckets = [] {
    prometheus::Histogram::BucketBoundaries b;
    for (int i : kBounds) b.push_back(dds::LatencyBucketUpperUs(i));
    return b;
  }();
  for (const auto& c : s.components) {
    const prometheus::Labels l{{"component", c.name}};
    impl_->up.Add(l).Set(c.state == State::kMissing ? 0 : 1);
    impl_->state.Add(l).Set(StateValue(c.state));
    impl_->status_age.Add(l).Set(c.status_age_s);
    impl_->offered.Add(l).Set(static_cast<double>(c.offered_deadline_missed));
    impl_->cpu.Add(l).Set(c.cpu_percent);
  }
  for (const auto& t : s.inputs) {
    const prometheus::Labels l{{"topic", t.topic}, {"consumer", t.consumer}};
    impl_->rate.Add(l).Set(t.rate_hz);
    impl_->deadline.Add(l).Set(static_cast<double>(t.deadline_missed));
    impl_->lost.Add(l).Set(static_cast<double>(t.samples_lost));
    impl_->live.Add(l).Set(static_cast<double>(t.liveliness_changes));
    for (int r = 0; r < dds::kRefusalReasons; ++r) {
      impl_->refused
          .Add({{"topic", t.topic},
                {"consumer", t.consumer},
                {"reason", dds::ToString(static_cast<dds::Refusal>(r))}})
          .Set(static_cast<double>(t.refused[r]));
    }
    impl_->age_p99.Add(l).Set(t.age_p99_us);
    auto& h =
        impl_->latency.Add({{"topic", t.topic},
                            {"consumer", t.consumer},
                            {"clock", ClockName(t.latency_cross_host, t.clocks_synchronised)}},
                           kBuckets);
    std::vector<double> increments(kBuckets.size() + 1, 0.0);
    double sum = 0.0;
    std::size_t b = 0;
    for (int i = 0; i < dds::kLatencyBuckets; ++i) {
      while (b < kBounds.size() && i > kBounds[b]) ++b;
      const auto n = static_cast<double>(t.new_latency_counts[i]);
      if (n == 0) continue;
      increments[b] += n;
      const double hi =
          i == dds::kLatencyBuckets - 1 ? t.latency_max_us : dds::LatencyBucketUpperUs(i);
      const double lo = i == 0 ? 0.0 : dds::LatencyBucketUpperUs(i - 1);
      sum += n * 0.5 * (lo + hi);
    }
    h.ObserveMultiple(increments, sum);
  }
}

}  // namespace shipland::monitor
