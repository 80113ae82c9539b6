// A component: its scenario, transport, endpoints (ports.cpp) and status (status_board.cpp),
// the start-up wait and the rejoin (the loops are in loops.cpp and run.cpp, the process main in
// process_main.cpp).
#include "shipland/components/component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "shipland/components/realtime.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/idl_bounds.hpp"
#include "shipland/sim/roles.hpp"

namespace shipland::components {

Component::Component(std::string name, const Options& options, dds::LoopbackBus* loopback)
    : name_(std::move(name)),
      config_(config::LoadScenarioFile(options.config, {options.mode, options.startup_timeout_s,
                                                        options.standby, options.restart})),
      mode_(config_.timing.mode),
      host_(options.host_name.empty() ? dds::HostName() : options.host_name),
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
  if (options.rejoin && !config_.standby.Restarts(name_)) {
    throw config::ConfigError("--rejoin: " + name_ +
                              " does not restart in this run (standby.restart or --restart)");
  }
  if (options.instance > 0 && !config_.standby.Has(name_)) {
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
  ports_ = std::make_unique<Ports>(name_, mode_, config_, faults_, *transport_, signal_,
                                   options.with_recorder, options.rejoin);
  board_ = std::make_unique<StatusBoard>(name_, *ports_, *transport_, host_, config_.digest,
                                         static_cast<std::uint16_t>(options.instance),
                                         options.clocks_synchronised);
  transfer_ = std::make_unique<StateTransfer>(*transport_, name_, options.instance, config_.digest,
                                              config_.scenario, config_.standby, lockstep(),
                                              config_.standby.Restarts(name_), options.rejoin);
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
    for (const auto& in : ports_->inputs()) {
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
  board_.reset();  // its thread reads the endpoints
  ports_.reset();  // readers first: their listeners may still be delivering
  transfer_.reset();
}

bool Component::Start() {
  ports_->CheckBound();  // the binding must be the topology's
  started_ns_ = dds::SteadyNowNs();
  board_->Start();
  return ports_->WaitForPeers(started_ns_, &Component::StopRequested);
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
    for (const auto& in : ports_->inputs()) polled += in->Poll();
    if (polled > 0) {
      spdlog::warn("{}: {} sample(s) found by polling while waiting for {}", name_, polled, what);
      continue;
    }
    if (dds::SteadyNowNs() - begin_ns < timeout_ns) continue;
    const std::string never = ports_->NeverHeard();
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

void Component::SetFigure(const std::string& name, double value) {
  board_->SetFigure(name, value);
}

void Component::Finish() {
  board_->FreezeCounts();
  // Asked to stop, the peers may be gone: do not wait for them long.
  ports_->WaitForAcknowledgments(StopRequested() ? 0.5 : 5.0);
  board_->Stop();
}

}  // namespace shipland::components
