// What binds a role (sim/role.hpp) to DDS: its command line, its scenario, its participant,
// its endpoints (Ports: inputs and outputs as the topology declares them, and their
// discovery), its ComponentStatus (StatusBoard), and the loops that drive the role in the two
// timing modes (loops.cpp, run.cpp). A binding creates its role, declares its inputs and
// outputs here and hands the role to Run; it does nothing else.
//
// Lifetimes: the endpoints are deleted, readers first, before the participant; so no
// middleware thread can reach a destroyed object, however a main returns.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/components/faults.hpp"
#include "shipland/components/input.hpp"
#include "shipland/components/ports.hpp"
#include "shipland/components/state_transfer.hpp"
#include "shipland/components/status_board.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/status_reporter.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/dds/transport.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::components {

struct Options {
  std::string config;
  int domain = 0;
  std::string log_level = "info";
  std::string mode;  // empty: the scenario's timing.mode
  std::string qos_file;
  bool with_recorder = false;       // a recorder subscribes to every output: wait for it too
  double startup_timeout_s = 0;     // > 0: replaces the scenario's timing.startup_timeout_s
  std::string host_name;            // the host named in ComponentStatus; empty: gethostname()
  bool clocks_synchronised = true;  // whether cross-host latency figures can be trusted
  std::string faults_file;          // a fault schedule beside the scenario's faults:
  std::string security_dir;  // DDS Security credentials (shipland security init); empty: none
  std::string security_mode = "encrypt";
  int instance = 0;     // 1: this process is its component's standby (launch --standby)
  std::string standby;  // --standby: replaces the scenario's standby.components
  std::string restart;  // --restart: replaces the scenario's standby.restart (on-failure)
  bool rejoin = false;  // --rejoin: a restarted process, which takes the other instance's state
  std::int64_t run_start_steady_ns = 0;  // --run-start: a restarted process joins a run under way
};

class Component {
 public:
  // Loads the scenario (throws config::ConfigError) and joins the domain (throws dds::DdsError),
  // or with a loopback bus, binds to it instead of DDS (for tests: several components in one
  // process). name must be a role of the topology.
  Component(std::string name, const Options& options, dds::LoopbackBus* loopback = nullptr);
  ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  // Where its readers and writers live (vessel_motion's live ROS 2 source reads there too).
  dds::Transport& transport() { return *transport_; }
  const config::ScenarioConfig& config() const { return config_; }
  const sim::Scenario& scenario() const { return config_.scenario; }
  const char* mode() const { return sim::ToString(mode_); }
  // The fault schedule: the scenario's faults: and those of --faults FILE, in time order.
  const std::vector<config::FaultSpec>& faults() const { return faults_; }
  bool lockstep() const { return mode_ == sim::TimingMode::kLockstep; }
  std::int64_t steps() const { return config_.scenario.ControlSteps(); }

  // The role's input on topic, as the topology declares it for this mode: its trigger inputs
  // (and in lockstep every input) wake the loop. Throws std::logic_error where the topology
  // says the role does not read topic in this mode (Ports).
  template <typename PubSubType>
  Input<PubSubType>& In(const char* topic) {
    return ports_->In<PubSubType>(topic);
  }
  // The role's input on topic where the topology has the role read it in this run (the mode,
  // the scenario), else nothing (vessel_motion's clock in lockstep, the plant's deck with
  // quadrotor.gear).
  template <typename PubSubType>
  void InWhereRead(const char* topic) {
    ports_->InWhereRead<PubSubType>(topic);
  }
  // The role's output on topic; its readers are counted from the topology (plus the recorder
  // with --with-recorder). Throws std::logic_error if the role does not write topic.
  template <typename PubSubType>
  dds::SampleWriter<typename PubSubType::type>& Out(const char* topic) {
    return ports_->Out<PubSubType>(topic);
  }
  // An output that is not a per-step topic (an event, such as the plant's Touchdown).
  template <typename PubSubType>
  dds::SampleWriter<typename PubSubType::type>& EventOut(const char* topic, const char* profile) {
    return ports_->EventOut<PubSubType>(topic, profile);
  }

  // Checks that every input and output the topology declares is bound, starts the status
  // thread, then waits until every input has matched its writer and every output its readers,
  // so that no step is published while discovery is still under way. False (logged) on
  // timeout or stop.
  bool Start();

  // The whole run of role in this component's timing mode, once its inputs and outputs are
  // bound: Start, then in lockstep Role::Step on the samples of each step (the topology's lag),
  // in realtime Role::StepLive paced on the steady clock (a paced role) or on its trigger's
  // samples (each input given as its InputSpec::pick says); every output of a step published
  // on its topic, the role's reports logged and its figures in the status; then End. The
  // process's exit status.
  int Run(sim::Role& role);

  // A summary figure (name with its unit) carried in every ComponentStatus from now on; at most
  // twelve (dds::kMaxFigures). Set before Finish, it is in the final status the recorder stores.
  void SetFigure(const std::string& name, double value);

  // Waits until the matched readers acknowledged everything written and reports STOPPED. The
  // deadline misses reported from here on are those counted up to now (the last step).
  void Finish();

  static bool StopRequested();

 private:
  // Lockstep: runs step(n) for n = 0 .. steps(), each once every input holds the sample that
  // step n needs (the topology's lag). False if step returns false or the wait fails.
  bool RunLockstep(const std::function<bool(std::int64_t n)>& step);
  // Realtime, for a paced role: step(n) for n = 0 .. steps() at the control period on the
  // steady clock (dds::SteadyNowNs, which a test may replace), or unpaced. Stops early on
  // SIGINT. After a stall (the loop more than two periods late), the steps that are past are
  // not run in a burst: skip(n) advances each without publishing, up to the step due now, and
  // the stall is counted: with skip, the figures stalls and stalled_steps.
  bool RunPaced(const std::function<bool(std::int64_t n)>& step, bool paced = true,
                const std::function<bool(std::int64_t n)>& skip = nullptr);
  // "done at t = 60 s", or where the loop was asked to stop: for a role's last log line.
  std::string EndText() const;
  // The end of a binding's main: its loop failed (ok false): 1. Else Finish(); then with a
  // failure (the run completed but failed, as a diverged loop) that line as an error and 1,
  // without one the end-of-run line and 0.
  int End(bool ok, const std::string& failure = "");
  // Realtime: step() each time a trigger input has new samples, and at least every tick,
  // until it returns kDone (true) or kFailed (false), or a stop is asked for (true). The step
  // says which step it answered last with Answered(n), for the end-of-run line.
  enum class Loop { kContinue, kDone, kFailed };
  bool RunWoken(const std::function<Loop()>& step, std::chrono::nanoseconds tick);
  // Step n is done and its outputs published: the loop's progress, and (a component that
  // restarts) its role's state offered every standby.state_period_s (StateTransfer).
  void Answered(std::int64_t n);
  // The end of a RunWoken step of a role that answers the samples of `trigger` (its view):
  // kDone once the last step is answered, or once the trigger's last step has waited
  // last_wait_s for what answers it (its peer is gone); kFailed once the trigger has been
  // silent for timing.startup_timeout_s; else kContinue. Each end is logged.
  Loop AnswersEnd(const sim::InputView& trigger, const std::string& trigger_topic,
                  double last_wait_s) const;
  class Reporter;
  class LiveStepper;
  bool RunLockstepRole(sim::Role& role, sim::RoleReport& report);
  bool RunPacedRole(sim::Role& role, sim::RoleReport& report);
  bool RunTriggeredRole(sim::Role& role, sim::RoleReport& report);
  // InputSpec::round_trip: state_to_command_* figures and a log line.
  void ReportRoundTrip();
  sim::topology::Mode topology_mode() const { return mode_; }
  // The scenario's realtime.components.<name> settings; throws for a refusal unless
  // realtime.on_refusal is continue.
  void ApplyRealtimeSettings(const config::RealtimeSchedConfig& rt);
  // Waits until ready() holds. False if asked to stop (SIGINT, SIGTERM), if an input was
  // never heard from within timing.startup_timeout_s, or if no progress was made for that
  // long; each failure is logged with what was awaited.
  bool WaitUntil(const std::function<bool()>& ready, const std::string& what);
  // Lockstep: the input whose writer's sample was refused for what it holds, or null; whether
  // step n may run (its inputs there, or one refused); step n, false where it cannot run.
  const InputBase* RefusedInput() const;
  bool InputsReady(std::int64_t n) const;
  // Lockstep: step n, false where it cannot run (an input refused a sample).
  bool StepOnce(std::int64_t n, const std::function<bool(std::int64_t)>& step);
  // timing.step_on in the mode this component runs (--mode may differ from the scenario's).
  bool StepsOnListener() const {
    using StepOn = config::TimingConfig::StepOn;
    return config_.timing.step_on == StepOn::kListener ||
           (config_.timing.step_on == StepOn::kDefault && lockstep());
  }
  // RunLockstep and RunWoken with timing.step_on: listener.
  bool RunLockstepOnListener(const std::function<bool(std::int64_t)>& step);
  bool RunWokenOnListener(const std::function<Loop()>& step, std::chrono::nanoseconds tick);
  // How long a wait goes before the readers are polled: 100 ms, or half the failover time where
  // a component of the run has a standby (a lockstep failover is decided at a poll: no sample
  // of the standby's comes to prompt it while the run waits for the step).
  std::chrono::nanoseconds PollPeriod() const {
    const double period_s =
        config_.standby.components.empty() ? 0.1 : std::min(0.1, config_.FailoverS() / 2);
    return std::chrono::nanoseconds(static_cast<std::int64_t>(period_s * 1e9));
  }
  // A trigger input holds samples not yet taken.
  bool TriggerBacklog() const;
  // --rejoin: the role restored from the other instance's state before the first step (which
  // is then the step after the state's); false where none could be taken.
  bool RejoinIfAsked();
  // Checks done() for up to timing.spin_us before the caller blocks; true once it holds.
  bool Spin(const std::function<bool()>& done);

  std::string name_;
  config::ScenarioConfig config_;
  std::vector<config::FaultSpec> faults_;
  sim::TimingMode mode_;
  std::string host_;
  bool rejoin_ = false;  // --rejoin
  std::unique_ptr<dds::Transport> transport_;
  dds::Signal signal_;  // what the inputs that wake the loop notify
  // The endpoints and the status, deleted before the transport (the status first: its thread
  // reads the endpoints' counters).
  std::unique_ptr<Ports> ports_;
  std::unique_ptr<StatusBoard> board_;
  std::unique_ptr<StateTransfer> transfer_;
  // The loops' progress.
  std::int64_t started_ns_ = 0;  // dds::SteadyNowNs() at the start-up wait's start
  std::int64_t stalls_ = 0, stalled_steps_ = 0;
  std::int64_t wakeups_ = 0;  // of the loop's thread, in WaitUntil and RunWoken
  std::int64_t last_step_ = -1;
  std::int64_t first_step_ = 0;  // a rejoined process: the step after its restored state's
};

// The whole main of a component: parses the command line (with --help), sets up logging,
// loads the scenario, runs body, and maps failures to one log line and a non-zero exit
// (2 for a bad command line or scenario, 1 for anything else).
// add_options, where given, registers the component's own options on the command line.
int RunComponent(int argc, char** argv, const std::string& name,
                 const std::function<int(Component&)>& body,
                 const std::function<void(CLI::App&)>& add_options = nullptr);

}  // namespace shipland::components
