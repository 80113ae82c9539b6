#include "shipland/components/status_board.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "shipland/dds/clock.hpp"
#include "shipland/dds/idl_bounds.hpp"

namespace shipland::components {

namespace {
constexpr std::int64_t kSilentAfter_ns = 500'000'000;
}  // namespace

StatusBoard::StatusBoard(const std::string& name, const Ports& ports, dds::Transport& transport,
                         const std::string& host, const std::string& digest, std::uint16_t instance,
                         bool clocks_synchronised)
    : name_(name),
      ports_(ports),
      clocks_synchronised_(clocks_synchronised),
      reporter_(std::make_unique<dds::StatusReporter>(
          transport.MakeWriter<msg::ComponentStatusPubSubType>(dds::topics::kComponentStatus,
                                                               dds::topics::kStatusWriterProfile),
          name, host, digest, instance)) {}

StatusBoard::~StatusBoard() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void StatusBoard::Start() {
  Publish(msg::STARTING);
  thread_ = std::thread([this] { Loop(); });
}

void StatusBoard::Loop() {
  std::int64_t next_ns = dds::SteadyNowNs();
  while (!stop_.load()) {
    next_ns += 1'000'000'000;
    // Short sleeps: a stop is seen within one.
    while (!stop_.load() && dds::SteadyNowNs() < next_ns) {
      dds::SleepUntilSteadyNs(std::min(next_ns, dds::SteadyNowNs() + 20'000'000));
    }
    if (stop_.load()) break;
    Publish(msg::RUNNING);
  }
}

void StatusBoard::Publish(msg::ComponentState state) {
  reporter_->Publish(state, [&](msg::ComponentStatus& s) { Fill(state, s); });
}

void StatusBoard::FreezeCounts() {
  if (counts_frozen_.load()) return;
  frozen_offered_ = 0;
  for (const auto& out : ports_.outputs()) {
    frozen_offered_ += out.counters->offered_deadline_missed.load();
  }
  frozen_requested_.clear();
  for (const auto& in : ports_.inputs()) {
    frozen_requested_.push_back(in->counters().requested_deadline_missed.load());
  }
  counts_frozen_.store(true, std::memory_order_release);
}

void StatusBoard::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  Publish(msg::STOPPED);
  reporter_->WaitForAcknowledgments(1.0);
}

void StatusBoard::SetFigure(const std::string& name, double value) {
  std::lock_guard<std::mutex> lock(figures_mutex_);
  for (auto& f : figures_) {
    if (f.first == name) {
      f.second = value;
      return;
    }
  }
  if (figures_.size() >= dds::kMaxFigures)
    throw std::logic_error(name_ + ": more than " + std::to_string(dds::kMaxFigures) + " figures");
  figures_.emplace_back(name, value);
}

void StatusBoard::Fill(msg::ComponentState state, msg::ComponentStatus& s) {
  std::uint64_t published = 0;
  std::uint32_t offered = 0;
  const bool frozen = counts_frozen_.load(std::memory_order_acquire);
  for (const auto& out : ports_.outputs()) {
    published += out.counters->published.load();
    offered += out.counters->offered_deadline_missed.load();
    msg::OutputStatus o;
    o.topic(out.topic);
    o.published(out.counters->published.load());
    o.last_seq(out.counters->last_seq.load());
    s.outputs().push_back(o);
  }
  s.samples_published(published);
  {
    std::lock_guard<std::mutex> lock(figures_mutex_);
    for (const auto& [n, v] : figures_) {
      msg::Figure f;
      f.name(n);
      f.value(v);
      s.figures().push_back(f);
    }
  }
  s.clocks_synchronised(clocks_synchronised_);
  s.offered_deadline_missed(frozen ? frozen_offered_ : offered);
  bool all_heard = true, any_silent = false;
  const std::int64_t now_ns = dds::SteadyNowNs();
  for (std::size_t k = 0; k < ports_.inputs().size(); ++k) {
    InputBase* in = ports_.inputs()[k].get();
    const dds::ReaderCounters& counters = in->counters();
    msg::InputStatus i;
    i.topic(in->topic());
    i.heard(counters.received.load() > 0);
    i.received(counters.received.load());
    i.last_seq(static_cast<std::uint64_t>(std::max<std::int64_t>(in->LatestSeq(), 0)));
    i.deadline_missed(frozen ? frozen_requested_[k] : counters.requested_deadline_missed.load());
    i.samples_lost(counters.samples_lost.load());
    i.liveliness_changes(counters.liveliness_changes.load());
    const dds::LatencyWindow latency = in->receive_latency().Drain();
    std::copy(latency.counts.begin(), latency.counts.end(), i.latency_hist().begin());
    i.latency_max_us(latency.max_us);
    i.latency_cross_host(latency.cross_host);
    const dds::LatencyWindow age = in->use_age().Drain();
    i.used(age.total);
    std::copy(age.counts.begin(), age.counts.end(), i.age_hist().begin());
    i.age_max_us(age.max_us);
    i.age_cross_host(age.cross_host);
    for (int k = 0; k < dds::kRefusalReasons; ++k) i.refused()[k] = counters.refused[k].load();
    i.last_refusal(counters.LastRefusal().substr(0, dds::kLastRefusalChars));
    i.source_instance(static_cast<std::int16_t>(counters.source_instance.load()));
    i.failovers(counters.failovers.load());
    i.last_failover_seq(counters.last_failover_seq.load());
    i.last_failover_from_seq(counters.last_failover_from_seq.load());
    all_heard = all_heard && i.heard();
    if (i.heard() && now_ns - in->LastReceiveSteadyNs() > kSilentAfter_ns) any_silent = true;
    s.inputs().push_back(i);
  }
  // Running: every input heard and none silent for over half a second. Deadline misses are
  // counted (per input and offered) but a late sample alone does not degrade the state.
  if (state == msg::RUNNING) {
    if (!all_heard) state = msg::STARTING;
    if (any_silent) state = msg::DEGRADED;
  }
  s.state(state);
}

}  // namespace shipland::components
