#include "shipland/components/component.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>

#include "shipland/dds/clock.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/teardown.hpp"
#include "shipland/security/security.hpp"
#include "shipland/sim/roles.hpp"

namespace shipland::components {

namespace {
constexpr std::int64_t kSilentAfter_ns = 500'000'000;
std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop.store(true);
}

}  // namespace

bool Component::StopRequested() {
  return g_stop.load();
}

Component::Component(std::string name, const Options& options, dds::LoopbackBus* loopback)
    : name_(std::move(name)),
      config_(config::LoadScenarioFile(options.config)),
      mode_(options.mode.empty() ? config_.timing.mode : config::ParseTimingMode(options.mode)),
      host_(options.host_name.empty() ? dds::HostName() : options.host_name),
      with_recorder_(options.with_recorder),
      clocks_synchronised_(options.clocks_synchronised),
      started_(std::chrono::steady_clock::now()) {
  sim::topology::Role(name_);  // throws for a name that is not a role
  faults_ = config_.faults;
  if (!options.faults_file.empty()) {
    for (const auto& f : config::LoadFaultsFile(options.faults_file)) faults_.push_back(f);
    std::stable_sort(faults_.begin(), faults_.end(),
                     [](const auto& a, const auto& b) { return a.at_s < b.at_s; });
  }
  if (options.startup_timeout_s > 0) config_.timing.startup_timeout_s = options.startup_timeout_s;
  const std::string qos = options.qos_file.empty() ? dds::DefaultQosFile() : options.qos_file;
  transport_ = loopback != nullptr ? std::make_unique<dds::Transport>(*loopback)
                                   : std::make_unique<dds::Transport>(options.domain, qos);
  status_ = std::make_unique<dds::StatusReporter>(
      transport_->MakeWriter<msg::ComponentStatusPubSubType>(dds::topics::kComponentStatus,
                                                             dds::topics::kStatusWriterProfile),
      name_, host_, config_.digest);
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
  for (const auto& spec : sim::topology::InputsOf(name_, topology_mode())) {
    const bool bound = std::any_of(inputs_.begin(), inputs_.end(),
                                   [&](const auto& in) { return in->topic() == spec.topic; });
    if (!bound) throw std::logic_error(name_ + " never bound its input " + spec.topic);
  }
  for (const auto& t : sim::topology::OutputsOf(name_)) {
    const bool bound = std::any_of(outputs_.begin(), outputs_.end(),
                                   [&](const auto& o) { return o.topic == t.name; });
    if (!bound) throw std::logic_error(name_ + " never bound its output " + t.name);
  }
  started_ = std::chrono::steady_clock::now();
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
  const auto timeout = std::chrono::duration<double>(config_.timing.startup_timeout_s);
  while (!missing_writers().empty() || !missing_readers().empty()) {
    if (g_stop.load()) return false;
    if (std::chrono::steady_clock::now() - started_ > timeout) {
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
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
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

bool Component::WaitUntil(const std::function<bool()>& ready, const std::string& what) {
  const auto timeout = std::chrono::duration<double>(config_.timing.startup_timeout_s);
  const auto begin = std::chrono::steady_clock::now();
  for (;;) {
    if (signal_.WaitFor([&] { return g_stop.load() || ready(); }, std::chrono::milliseconds(100))) {
      if (g_stop.load()) {
        spdlog::info("{}: asked to stop while waiting for {}", name_, what);
        return false;
      }
      return true;
    }
    // 100 ms without the awaited sample: take what the readers hold, in case a data-available
    // notification was missed.
    std::size_t polled = 0;
    for (const auto& in : inputs_) polled += in->Poll();
    if (polled > 0) {
      spdlog::warn("{}: {} sample(s) found by polling while waiting for {}", name_, polled, what);
      continue;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - begin < timeout) continue;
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

bool Component::RunLockstep(const std::function<bool(std::int64_t)>& step) {
  for (std::int64_t n = 0; n <= steps(); ++n) {
    // Step n needs sample n - lag of every input (sim/topology.cpp).
    // A sample refused for what it holds (NaN, outside the envelope) never comes again: in
    // lockstep the run cannot go on, and says why at once instead of timing out.
    auto refused = [this]() -> const InputBase* {
      for (const auto& in : inputs_) {
        const auto& r = in->counters().refused;
        if (r[static_cast<int>(dds::Refusal::kNotFinite)].load() > 0 ||
            r[static_cast<int>(dds::Refusal::kOutOfEnvelope)].load() > 0) {
          return in.get();
        }
      }
      return nullptr;
    };
    auto ready = [this, n, &refused] {
      if (refused() != nullptr) return true;
      for (const auto& in : inputs_) {
        if (in->LatestSeq() < n - in->spec().lag) return false;
      }
      return true;
    };
    if (!WaitUntil(ready, "the inputs of step " + std::to_string(n))) return false;
    if (const InputBase* in = refused()) {
      spdlog::error(
          "{}: step {}: a {} sample was refused ({}): a lockstep run cannot go on without it "
          "(the loop diverged, or a component is misconfigured)",
          name_, n, in->topic(), in->counters().LastRefusal());
      return false;
    }
    if (!step(n)) return false;
    last_step_ = n;
  }
  return true;
}

bool Component::RunLockstep(
    sim::Role& role,
    const std::function<bool(std::int64_t n, const sim::StepSamples& out)>& publish) {
  return RunLockstep([&](std::int64_t n) {
    sim::StepSamples in, out;
    std::string why;
    for (const auto& input : inputs_) {
      if (!input->GatherForStep(n, in, &why)) {
        spdlog::error("{}: {}", name_, why);
        return false;
      }
    }
    if (!role.Step(n, in, out)) {
      spdlog::error("{}", role.NoOutput(n));
      return false;
    }
    return publish(n, out);
  });
}

bool Component::RunPaced(const std::function<bool(std::int64_t)>& step, bool paced,
                         const std::function<bool(std::int64_t)>& skip) {
  const std::int64_t period = std::llround(config_.scenario.sim.control_dt_s * 1e9);
  const std::int64_t t0 = dds::SteadyNowNs();
  // Every paced role reports its stalls, whether or not it had one.
  auto report = [this, &skip](bool ok) {
    if (skip) {
      SetFigure("stalls", static_cast<double>(stalls_));
      SetFigure("stalled_steps", static_cast<double>(stalled_steps_));
    }
    return ok;
  };
  for (std::int64_t n = 0; n <= steps() && !StopRequested(); ++n) {
    if (paced) {
      const std::int64_t due = t0 + n * period;
      std::int64_t now = dds::SteadyNowNs();
      while (now < due && !StopRequested()) {
        dds::SleepUntilSteadyNs(due);
        now = dds::SteadyNowNs();
      }
      if (StopRequested()) break;
      // Late (also when the stall came during the sleep, as a SIGSTOP does).
      if (skip && now - due > std::max<std::int64_t>(2 * period, 10'000'000)) {
        // A stall: the step due now is where the vehicles are; the ones in between pass
        // without being published.
        const std::int64_t now_step = std::min<std::int64_t>((now - t0) / period, steps());
        if (now_step > n) {
          ++stalls_;
          stalled_steps_ += now_step - n;
          const double late_ms = static_cast<double>(now - due) * 1e-6;
          spdlog::log(late_ms > 100.0 ? spdlog::level::warn : spdlog::level::debug,
                      "{}: stalled for {:.1f} ms: {} step(s) integrated without publishing", name_,
                      late_ms, now_step - n);
          for (; n < now_step; ++n) {
            if (!skip(n)) return report(false);
          }
        }
      }
    }
    if (!step(n)) return report(false);
    last_step_ = n;
  }
  return report(true);
}

int Component::End(bool ok, const std::string& failure) {
  if (!ok) return 1;
  Finish();
  if (!failure.empty()) {
    spdlog::error("{}", failure);
    return 1;
  }
  spdlog::info("{}", EndText());
  return 0;
}

std::string Component::EndText() const {
  const double t = sim::StepTime(config_.scenario, std::max<std::int64_t>(last_step_, 0));
  if (last_step_ >= steps()) return fmt::format("done at t = {} s", t);
  return fmt::format("stopped at step {} (t = {} s) of {}", last_step_, t, steps());
}

bool Component::RunWoken(const std::function<Loop()>& step, std::chrono::nanoseconds tick) {
  // Freshness means something once every input has been heard from; before, the startup
  // timeout is what applies.
  if (!WaitUntil([this] { return NeverHeard().empty(); }, "the first sample of every input")) {
    return StopRequested();
  }
  auto backlog = [this] {
    for (const auto& in : inputs_) {
      if (in->spec().trigger && in->HasBacklog()) return true;
    }
    return false;
  };
  for (;;) {
    signal_.WaitFor([&] { return g_stop.load() || backlog(); }, tick);
    if (g_stop.load()) return true;
    switch (step()) {
      case Loop::kContinue:
        break;
      case Loop::kDone:
        return true;
      case Loop::kFailed:
        return false;
    }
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
    i.last_refusal(counters.LastRefusal().substr(0, 120));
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
  auto next = std::chrono::steady_clock::now();
  while (!status_stop_.load()) {
    next += std::chrono::seconds(1);
    while (!status_stop_.load() && std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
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
  if (figures_.size() >= 8) throw std::logic_error(name_ + ": more than 8 figures");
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

int RunComponent(int argc, char** argv, const std::string& name,
                 const std::function<int(Component&)>& body,
                 const std::function<void(CLI::App&)>& add_options) {
  dds::InstallLastResort(name);
  const sim::topology::RoleSpec& role = sim::topology::Role(name);
  CLI::App app{std::string(role.side) == "ship" ? std::string("Ship side: ") + role.summary
                                                : std::string("Air side: ") + role.summary,
               name};
  Options o;
  app.add_option("--config", o.config, "scenario file, e.g. configs/paper.yaml")->required();
  app.add_option("--domain", o.domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--mode", o.mode, "override the scenario's timing.mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--qos", o.qos_file, "Fast DDS XML QoS profile file (default: the project's)");
  app.add_flag("--with-recorder", o.with_recorder,
               "a recorder reads every output: wait until it is subscribed before the first step");
  app.add_option("--startup-timeout", o.startup_timeout_s,
                 "seconds to wait for every peer before the first step (default: the scenario's "
                 "timing.startup_timeout_s)")
      ->check(CLI::Range(1.0e-9, 1.0e9));
  app.add_option("--host-name", o.host_name,
                 "the host named in ComponentStatus (default: this machine's host name)");
  app.add_flag("!--clocks-unsynchronised", o.clocks_synchronised,
               "this host's clock is not synchronised with the others': ComponentStatus says so "
               "and the monitor marks cross-host latency as unusable");
  app.add_option("--faults", o.faults_file,
                 "a fault schedule (YAML with faults:) to apply beside the scenario's: this "
                 "component applies the drop, delay and corrupt faults of the topics it writes")
      ->check(CLI::ExistingFile);
  app.add_option(
      "--security", o.security_dir,
      "DDS Security: a host's directory from `shipland security init` (or the init "
      "directory); the component joins with its own identity and permissions, and "
      "refuses to start (exit 2) when a file is missing, expired or not signed by its CA");
  app.add_option("--security-mode", o.security_mode,
                 "encrypt (default) or sign: which of the directory's governance documents applies")
      ->check(CLI::IsMember({"encrypt", "sign"}));
  if (add_options) add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(o.log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [" + name + "] [%^%l%$] %v");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  dds::FastDdsLogGuard log_guard;
  if (!o.security_dir.empty()) {
    try {
      security::Enable(o.security_dir, o.host_name.empty() ? "local" : o.host_name, name,
                       security::ModeFromString(o.security_mode));
    } catch (const security::SecurityError& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  try {
    auto c = std::make_unique<Component>(name, o);
    for (const auto& w : c->config().warnings) spdlog::debug("{}", w);
    const int rc = body(*c);
    // Its samples are out and acknowledged (Finish): a middleware that hangs in its teardown
    // does not keep the process.
    if (!dds::TearDownWithin(name, dds::kTeardownBoundS, [&c] { c.reset(); })) {
      dds::ExitNow(rc);
    }
    return rc;
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory");
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace shipland::components
