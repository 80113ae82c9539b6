// A component: its scenario, transport, inputs and outputs, the start-up wait, its
// ComponentStatus (the loops are in loops.cpp, the process main in process_main.cpp).
#include "shipland/components/component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "shipland/components/realtime.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/idl_bounds.hpp"
#include "shipland/sim/roles.hpp"

namespace shipland::components {

namespace {
constexpr std::int64_t kSilentAfter_ns = 500'000'000;
}  // namespace

Component::Component(std::string name, const Options& options, dds::LoopbackBus* loopback)
    : name_(std::move(name)),
      config_(config::LoadScenarioFile(options.config, {options.mode, options.startup_timeout_s,
                                                        options.standby, options.restart})),
      mode_(config_.timing.mode),
      host_(options.host_name.empty() ? dds::HostName() : options.host_name),
      with_recorder_(options.with_recorder),
      clocks_synchronised_(options.clocks_synchronised),
      started_ns_(dds::SteadyNowNs()) {
  sim::topology::Role(name_);  // throws for a name that is not a role
  faults_ = config_.faults;
  if (!options.faults_file.empty()) {
    for (const auto& f : config::LoadFaultsFile(options.faults_file)) faults_.push_back(f);
    std::stable_sort(faults_.begin(), faults_.end(),
                     [](const auto& a, const auto& b) { return a.at_s < b.at_s; });
  }
  config::CheckStandby(config_, options.config);
  if (options.run_start_steady_ns > 0) dds::RunStartSteadyNs().store(options.run_start_steady_ns);
  rejoin_ = options.rejoin;
  if (options.rejoin && !config_.scenario.standby.Restarts(name_)) {
    throw config::ConfigError("--rejoin: " + name_ +
                              " does not restart in this run (standby.restart or --restart)");
  }
  if (options.instance > 0 && !config_.scenario.standby.Has(name_)) {
    throw config::ConfigError("--instance " + std::to_string(options.instance) + ": " + name_ +
                              " runs no standby in this run (standby.components or --standby)");
  }
  // Before the participant, so that the middleware's threads inherit it.
  if (const auto* rt = config_.realtime.For(name_); rt != nullptr && loopback == nullptr) {
    ApplyRealtimeSettings(*rt);
  }
  const std::string qos = options.qos_file.empty() ? dds::DefaultQosFile() : options.qos_file;
  transport_ = loopback != nullptr ? std::make_unique<dds::Transport>(*loopback)
                                   : std::make_unique<dds::Transport>(options.domain, qos);
  transport_->set_instance(static_cast<std::uint16_t>(options.instance));
  status_ = std::make_unique<dds::StatusReporter>(
      transport_->MakeWriter<msg::ComponentStatusPubSubType>(dds::topics::kComponentStatus,
                                                             dds::topics::kStatusWriterProfile),
      name_, host_, config_.digest, static_cast<std::uint16_t>(options.instance));
  transfer_ = std::make_unique<StateTransfer>(
      *transport_, name_, options.instance, config_.digest, config_.scenario, lockstep(),
      config_.scenario.standby.Restarts(name_), options.rejoin);
}

void Component::Answered(std::int64_t n) {
  last_step_ = std::max(last_step_, n);
  if (auto hot = transfer_->Hot(n)) {
    SetFigure("rejoin_steps", static_cast<double>(hot->first));
    SetFigure("rejoin_ms", hot->second);
  }
  transfer_->Offer(n);
}

bool Component::RejoinIfAsked() {
  if (!transfer_->rejoining()) return true;
  if (!transfer_->bound()) throw std::logic_error(name_ + ": --rejoin with no role bound");
  // Realtime: a state no more than two periods behind the newest input (a newer one is coming).
  // Lockstep: one whose next step every input has received, and every one since (its readers
  // are volatile: no history from step 1; their first live samples may skip steps).
  auto usable = [this](std::int64_t step) -> std::string {
    if (lockstep() && step >= steps()) return "";  // the run's last step: nothing follows
    std::int64_t newest = -1;
    for (const auto& in : inputs_) {
      newest = std::max(newest, in->LatestSeq());
      if (!lockstep() || in->spec().lag > 1) continue;
      const std::int64_t first = in->ContiguousFrom();
      if (first < 0 || first > step + 1 - in->spec().lag) {
        return std::string(in->spec().topic) +
               (first < 0 ? " has no sample yet"
                          : " has every step only from " + std::to_string(first));
      }
    }
    if (lockstep() || step + 2 * transfer_->period_steps() >= newest) return "";
    return "more than two state periods behind the newest input, of step " + std::to_string(newest);
  };
  const auto step = transfer_->Rejoin(usable, [] { return StopRequested(); });
  if (!step) return false;
  first_step_ = *step + 1;
  if (first_step_ > steps()) {
    spdlog::warn(
        "{}: the run had reached its last step, {}, before this process could rejoin: nothing "
        "is left to compute",
        name_, *step);
  }
  return true;
}

void Component::ApplyRealtimeSettings(const config::RealtimeSchedConfig& rt) {
  std::vector<std::string> applied;
  const auto refused = ApplyRealtime("realtime.components[" + name_ + "]", rt, &applied);
  if (!refused.empty() && !config_.realtime.best_effort) {
    std::string all;
    for (const auto& r : refused) all += (all.empty() ? "" : "; ") + r;
    throw std::runtime_error(config_.source + ": " + all +
                             " (realtime.on_refusal: continue runs on without it)");
  }
  for (const auto& r : refused) {
    spdlog::warn("{}: {}; running on without it (realtime.on_refusal: continue)", name_, r);
  }
  std::string text;
  for (const auto& a : applied) text += (text.empty() ? "" : ", ") + a;
  if (!text.empty()) spdlog::info("{}: real-time settings: {}", name_, text);
}

Component::~Component() {
  status_stop_.store(true);
  if (status_thread_.joinable()) status_thread_.join();
  inputs_.clear();  // readers first: their listeners may still be delivering
  writers_.clear();
  status_.reset();  // all before the participant goes
}

bool Component::Start() {
  // The binding must be the topology's: every declared input and output bound.
  for (const auto& spec : sim::topology::InputsOf(name_, topology_mode(), &scenario())) {
    const bool bound = std::any_of(inputs_.begin(), inputs_.end(),
                                   [&](const auto& in) { return in->topic() == spec.topic; });
    if (!bound) throw std::logic_error(name_ + " never bound its input " + spec.topic);
  }
  for (const auto& t : sim::topology::OutputsOf(name_)) {
    const bool bound = std::any_of(outputs_.begin(), outputs_.end(),
                                   [&](const auto& o) { return o.topic == t.name; });
    if (!bound) throw std::logic_error(name_ + " never bound its output " + t.name);
  }
  started_ns_ = dds::SteadyNowNs();
  PublishStatus(msg::STARTING);
  status_thread_ = std::thread([this] { StatusLoop(); });
  // Inputs without a writer, and outputs short of readers, as text (empty when all is there).
  auto missing_writers = [this] {
    std::string out;
    for (const auto& in : inputs_) {
      if (in->counters().matched.load() < 1) out += (out.empty() ? "" : ", ") + in->topic();
    }
    return out;
  };
  auto missing_readers = [this] {
    std::string out;
    for (const auto& o : outputs_) {
      const int n = o.counters->matched.load();
      if (n < o.readers) {
        out += (out.empty() ? "" : ", ") + o.topic + " (" + std::to_string(n) + " of " +
               std::to_string(o.readers) + ")";
      }
    }
    return out;
  };
  const std::int64_t timeout_ns = dds::SecondsToNs(config_.timing.startup_timeout_s);
  while (!missing_writers().empty() || !missing_readers().empty()) {
    if (StopRequested()) return false;
    if (dds::SteadyNowNs() - started_ns_ > timeout_ns) {
      const std::string where = fmt::format("within timing.startup_timeout_s = {} s on {}",
                                            config_.timing.startup_timeout_s, transport_->Name());
      if (!missing_writers().empty()) {
        spdlog::error("{}: never heard from {} (no writer discovered {})", name_, missing_writers(),
                      where);
      }
      if (!missing_readers().empty()) {
        spdlog::error("{}: too few readers of {} discovered {}", name_, missing_readers(), where);
      }
      return false;
    }
    dds::SleepUntilSteadyNs(dds::SteadyNowNs() + 5'000'000);
  }
  spdlog::debug("{}: every peer discovered", name_);
  return true;
}

std::string Component::NeverHeard() const {
  std::string out;
  for (const auto& in : inputs_) {
    if (!in->heard()) out += (out.empty() ? "" : ", ") + in->topic();
  }
  return out;
}

bool Component::Spin(const std::function<bool()>& done) {
  if (config_.timing.spin_us <= 0.0) return false;
  const std::int64_t until =
      dds::SteadyNowNs() + static_cast<std::int64_t>(config_.timing.spin_us * 1e3);
  do {
    if (done()) return true;
    __builtin_ia32_pause();
  } while (dds::SteadyNowNs() < until);
  return false;
}

bool Component::WaitUntil(const std::function<bool()>& ready, const std::string& what) {
  const std::int64_t timeout_ns = dds::SecondsToNs(config_.timing.startup_timeout_s);
  const std::int64_t begin_ns = dds::SteadyNowNs();
  std::int64_t checks = 0;
  auto done = [&] {
    ++checks;
    return StopRequested() || ready();
  };
  for (;;) {
    // A bounded spin first where one is configured, then blocking until a sample wakes us.
    bool got = Spin(done);
    if (!got) {
      checks = 0;
      got = signal_.WaitFor(done, PollPeriod());
      // One check before it blocks, then one per wake-up of this thread.
      wakeups_ += std::max<std::int64_t>(checks - 1, 0);
    }
    if (got) {
      if (StopRequested()) {
        spdlog::info("{}: asked to stop while waiting for {}", name_, what);
        return false;
      }
      return true;
    }
    // A poll period without the awaited sample: take what the readers hold, in case a
    // data-available notification was missed (and a failover is due).
    std::size_t polled = 0;
    for (const auto& in : inputs_) polled += in->Poll();
    if (polled > 0) {
      spdlog::warn("{}: {} sample(s) found by polling while waiting for {}", name_, polled, what);
      continue;
    }
    if (dds::SteadyNowNs() - begin_ns < timeout_ns) continue;
    const std::string never = NeverHeard();
    if (!never.empty()) {
      spdlog::error(
          "{}: never heard from {} (no sample within timing.startup_timeout_s = {} s "
          "on {})",
          name_, never, config_.timing.startup_timeout_s, transport_->Name());
    } else {
      spdlog::error("{}: no progress for {} s while waiting for {}", name_,
                    config_.timing.startup_timeout_s, what);
    }
    return false;
  }
}

void Component::PublishStatus(msg::ComponentState state) {
  status_->Publish(state, [&](msg::ComponentStatus& s) { FillStatus(state, s); });
}

void Component::FillStatus(msg::ComponentState state, msg::ComponentStatus& s) {
  std::uint64_t published = 0;
  std::uint32_t offered = 0;
  const bool frozen = counts_frozen_.load(std::memory_order_acquire);
  for (const auto& out : outputs_) {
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
  for (std::size_t k = 0; k < inputs_.size(); ++k) {
    InputBase* in = inputs_[k].get();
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

void Component::StatusLoop() {
  std::int64_t next_ns = dds::SteadyNowNs();
  while (!status_stop_.load()) {
    next_ns += 1'000'000'000;
    // Short sleeps: a stop is seen within one.
    while (!status_stop_.load() && dds::SteadyNowNs() < next_ns) {
      dds::SleepUntilSteadyNs(std::min(next_ns, dds::SteadyNowNs() + 20'000'000));
    }
    if (status_stop_.load() || finished_.load()) break;
    PublishStatus(msg::RUNNING);
  }
}

void Component::SetFigure(const std::string& name, double value) {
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

void Component::Finish() {
  if (!counts_frozen_.load()) {
    frozen_offered_ = 0;
    for (const auto& out : outputs_)
      frozen_offered_ += out.counters->offered_deadline_missed.load();
    frozen_requested_.clear();
    for (const auto& in : inputs_) {
      frozen_requested_.push_back(in->counters().requested_deadline_missed.load());
    }
    counts_frozen_.store(true, std::memory_order_release);
  }
  // Asked to stop, the peers may be gone: do not wait for them long.
  const double wait_s = StopRequested() ? 0.5 : 5.0;
  for (const auto& out : outputs_) {
    if (!out.wait_for_acks(wait_s)) {
      spdlog::warn("{}: not every reader acknowledged the last samples within {} s", name_, wait_s);
    }
  }
  finished_.store(true);
  status_stop_.store(true);
  if (status_thread_.joinable()) status_thread_.join();
  PublishStatus(msg::STOPPED);
  status_->WaitForAcknowledgments(1.0);
}

}  // namespace shipland::components
