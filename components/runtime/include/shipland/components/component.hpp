// What every component process shares: its command line, its scenario, its participant, its
// inputs and outputs, a ComponentStatus once a second, and waiting for inputs with a watchdog
// for those never heard from (DDS raises no deadline event before a first sample).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"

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
};

class Component {
 public:
  // Loads the scenario (throws config::ConfigError) and joins the domain (throws dds::DdsError).
  Component(std::string name, const Options& options);
  ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  const config::ScenarioConfig& config() const { return config_; }
  const sim::Scenario& scenario() const { return config_.scenario; }
  const std::string& mode() const { return mode_; }
  bool lockstep() const { return mode_ == "lockstep"; }
  dds::Participant& participant() { return *participant_; }

  // A per-step input. tap, where given, sees every sample on the middleware thread and must
  // only hand it off. With wakes_loop, its new samples wake WaitUntil; an input the loop only
  // reads alongside another (its trigger) need not, and then costs no wake-up per sample (it
  // is still seen at the next wake-up, or by the 100 ms poll). The component marks the samples
  // it uses (Reader::MarkUsed) for the age-at-use figures of its status.
  template <typename PubSubType>
  dds::Reader<PubSubType>& Input(const char* topic,
                                 typename dds::Reader<PubSubType>::Tap tap = nullptr,
                                 bool wakes_loop = true) {
    auto r = std::make_shared<dds::Reader<PubSubType>>(
        *participant_, topic, dds::topics::StepReaderProfile(mode_), std::move(tap),
        wakes_loop ? &signal_ : nullptr);
    auto* raw = r.get();
    inputs_.push_back(InputEntry{topic, &raw->counters(),
                                 [raw]() -> std::uint64_t {
                                   const auto latest = raw->mailbox().Latest();
                                   return latest ? latest->sample.stamp().seq() : 0;
                                 },
                                 [raw]() { return raw->Poll(); },
                                 [raw]() -> std::int64_t {
                                   const auto latest = raw->mailbox().Latest();
                                   return latest ? latest->receive_steady_ns : 0;
                                 },
                                 &raw->receive_latency(), &raw->use_age()});
    endpoints_.push_back(std::move(r));
    return *raw;
  }

  // A per-step output read by `readers` other components (the recorder not counted).
  template <typename PubSubType>
  dds::Writer<PubSubType>& Output(const char* topic, int readers) {
    auto w = std::make_shared<dds::Writer<PubSubType>>(*participant_, topic,
                                                       dds::topics::StepWriterProfile(mode_));
    auto* raw = w.get();
    outputs_.push_back(OutputEntry{topic, &raw->counters(), readers + (with_recorder_ ? 1 : 0),
                                   [raw](double s) { return raw->WaitForAcknowledgments(s); }});
    endpoints_.push_back(std::move(w));
    return *raw;
  }

  // Starts the status thread, then waits until every input has matched its writer and every
  // output its readers, so that no step is published while discovery is still under way.
  // False (logged) on timeout or stop.
  bool Start();

  // Waits until ready() holds. Returns false if the component is asked to stop (SIGINT,
  // SIGTERM), if an input was never heard from within timing.startup_timeout_s, or if no
  // progress was made for that long; each failure is logged with what was awaited.
  bool WaitUntil(const std::function<bool()>& ready, const std::string& what);

  // Waits until the matched readers acknowledged everything written and reports STOPPED.
  void Finish();

  static bool StopRequested();

 private:
  struct InputEntry {
    std::string topic;
    const dds::ReaderCounters* counters;
    std::function<std::uint64_t()> last_seq;
    std::function<std::size_t()> poll;
    std::function<std::int64_t()> last_receive_ns;
    dds::LatencyHistogram* receive_latency;
    dds::LatencyHistogram* use_age;
  };
  struct OutputEntry {
    std::string topic;
    const dds::WriterCounters* counters;
    int readers;
    std::function<bool(double)> wait_for_acks;
  };
  void StatusLoop();
  void PublishStatus(msg::ComponentState state);
  std::string NeverHeard() const;

  std::string name_;
  config::ScenarioConfig config_;
  std::string mode_;
  std::string host_;
  bool with_recorder_;
  bool clocks_synchronised_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::ComponentStatusPubSubType>> status_writer_;
  dds::Signal signal_;
  std::vector<InputEntry> inputs_;
  std::vector<OutputEntry> outputs_;
  std::vector<std::shared_ptr<void>> endpoints_;
  std::chrono::steady_clock::time_point started_;
  std::atomic<bool> finished_{false};
  std::atomic<bool> status_stop_{false};
  std::thread status_thread_;
};

// The whole main of a component: parses the command line (with --help), sets up logging,
// loads the scenario, runs body, and maps failures to one log line and a non-zero exit
// (2 for a bad command line or scenario, 1 for anything else).
// add_options, where given, registers the component's own options on the command line.
int RunComponent(int argc, char** argv, const std::string& name, const std::string& description,
                 const std::function<int(Component&)>& body,
                 const std::function<void(CLI::App&)>& add_options = nullptr);

}  // namespace shipland::components
