// A component's endpoints: its inputs and outputs as the topology (sim/topology.hpp) declares
// them for its role and mode, their discovery, and the publication of a step's outputs.
//
// Lifetimes: every input owns what its reader's listener fills (mailbox, backlog, history);
// Close deletes the inputs, readers first, then the writers, before the participant goes, so
// that no middleware thread can reach a destroyed object.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/components/faults.hpp"
#include "shipland/components/input.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/dds/transport.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/sim/role.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::components {

class Ports {
 public:
  // The endpoints of role `name` on transport in mode, for a run of config with the fault
  // schedule faults; signal is what the inputs that wake the loop notify. with_recorder: a
  // recorder reads every output too. rejoin: a restarted process joining a run under way.
  Ports(std::string name, sim::TimingMode mode, const config::ScenarioConfig& config,
        const std::vector<config::FaultSpec>& faults, dds::Transport& transport,
        dds::Signal& signal, bool with_recorder, bool rejoin)
      : name_(std::move(name)),
        mode_(mode),
        config_(config),
        faults_(faults),
        transport_(transport),
        signal_(signal),
        with_recorder_(with_recorder),
        rejoin_(rejoin) {}
  ~Ports() { Close(); }
  Ports(const Ports&) = delete;
  Ports& operator=(const Ports&) = delete;

  // The role's input on topic, as the topology declares it for this mode: its trigger inputs
  // (and in lockstep every input) wake the loop. Throws std::logic_error where the topology
  // says the role does not read topic in this mode.
  template <typename PubSubType>
  Input<PubSubType>& In(const char* topic) {
    const auto* spec = sim::topology::FindInput(name_, topic, mode_, &scenario());
    if (spec == nullptr) {
      throw std::logic_error(name_ + " does not read " + topic + " in " + sim::ToString(mode_) +
                             " (sim/topology.cpp)");
    }
    dds::Signal* signal = lockstep() || spec->wakes() ? &signal_ : nullptr;
    using Sample = typename PubSubType::type;
    auto make = [&](typename dds::SampleReader<Sample>::Tap tap) {
      return transport_.MakeReader<PubSubType>(
          topic,
          dds::topics::StepProfile(rejoin_ ? dds::topics::StepEndpoint::kRejoinReader
                                           : dds::topics::StepEndpoint::kReader,
                                   mode_),
          std::move(tap), signal,
          // A rejoiner joins a lockstep run late: its first live samples may skip steps (kAny);
          // it goes on from a state after them (RejoinIfAsked).
          dds::MakeStepGate<Sample>(topic, scenario(), config_.standby,
                                    !lockstep() ? dds::StepRule::kRealtime
                                    : rejoin_   ? dds::StepRule::kAny
                                                : dds::StepRule::kLockstep),
          StepDeadlineS(topic));
    };
    auto in = std::make_unique<Input<PubSubType>>(*spec, !lockstep(), make,
                                                  transport_.instance() > 0 || rejoin_);
    auto* raw = in.get();
    inputs_.push_back(std::move(in));
    return *raw;
  }

  // The role's input on topic where the topology has the role read it in this run (the mode,
  // the scenario), else nothing (vessel_motion's clock in lockstep, the plant's deck with
  // quadrotor.gear).
  template <typename PubSubType>
  void InWhereRead(const char* topic) {
    if (sim::topology::FindInput(name_, topic, mode_, &scenario()) != nullptr) {
      In<PubSubType>(topic);
    }
  }

  // The role's output on topic; its readers are counted from the topology (plus the recorder
  // with --with-recorder). Throws std::logic_error if the role does not write topic.
  template <typename PubSubType>
  dds::SampleWriter<typename PubSubType::type>& Out(const char* topic) {
    if (sim::topology::Topic(topic).writer != name_) {
      throw std::logic_error(name_ + " does not write " + topic + " (sim/topology.cpp)");
    }
    using Sample = typename PubSubType::type;
    std::unique_ptr<dds::SampleWriter<Sample>> w = transport_.MakeWriter<PubSubType>(
        topic,
        dds::topics::StepProfile(dds::topics::StepEndpoint::kWriter, mode_,
                                 !config_.standby.components.empty()),
        StepDeadlineS(topic));
    // The schedule's faults on this topic are applied here, where it is written.
    std::vector<config::FaultSpec> faults;
    for (const auto& f : faults_) {
      if (f.topic == topic && f.kind != config::FaultSpec::Kind::kSecondWriter) faults.push_back(f);
    }
    if (!faults.empty()) w = std::make_unique<FaultyWriter<Sample>>(std::move(w), faults);
    auto* raw = w.get();
    const int readers = sim::topology::ReaderCount(topic, mode_, &scenario(), &config_.standby) +
                        (with_recorder_ ? 1 : 0);
    outputs_.push_back(OutputEntry{topic, &raw->counters(), readers,
                                   [raw](double s) { return raw->WaitForAcknowledgments(s); },
                                   Emitter<Sample>(raw)});
    writers_.push_back(std::shared_ptr<void>(std::move(w)));
    return *raw;
  }

  // An output that is not a per-step topic (an event, such as the plant's Touchdown): the
  // component owns its writer as it owns the others; with --with-recorder, Start waits for the
  // recorder's reader and Finish for its acknowledgement.
  template <typename PubSubType>
  dds::SampleWriter<typename PubSubType::type>& EventOut(const char* topic, const char* profile) {
    std::unique_ptr<dds::SampleWriter<typename PubSubType::type>> w =
        transport_.MakeWriter<PubSubType>(topic, profile);
    auto* raw = w.get();
    outputs_.push_back(OutputEntry{topic, &raw->counters(), with_recorder_ ? 1 : 0,
                                   [raw](double s) { return raw->WaitForAcknowledgments(s); },
                                   Emitter<typename PubSubType::type>(raw)});
    writers_.push_back(std::shared_ptr<void>(std::move(w)));
    return *raw;
  }

  // Throws std::logic_error for an input or output the topology declares that is not bound.
  void CheckBound() const;
  // Waits until every input has matched its writer and every output its readers (discovery),
  // until started_ns + timing.startup_timeout_s; false (logged) on timeout or stop().
  bool WaitForPeers(std::int64_t started_ns, const std::function<bool()>& stop) const;
  // Publishes each output's sample of a step's outputs, with what they answer (the inputs'
  // samples given last: the state a command answers, the vessel sample of its status).
  void Emit(const sim::StepSamples& out);
  // Waits up to wait_s for every matched reader to acknowledge each output; false for one that
  // did not (logged).
  void WaitForAcknowledgments(double wait_s) const;
  // The inputs and outputs deleted, readers first.
  void Close() {
    inputs_.clear();
    writers_.clear();
  }

  // The inputs never heard from, as text (empty when every one was).
  std::string NeverHeard() const;
  // Lockstep: the input whose writer's sample was refused for what it holds, or null; whether
  // step n may run (its inputs there, or one refused).
  const InputBase* RefusedInput() const;
  bool InputsReady(std::int64_t n) const;
  // A trigger input holds samples not yet taken.
  bool TriggerBacklog() const;
  // Realtime: every input was heard, has no writer any more, and its newest sample is of one of
  // the horizon's last steps (kEndSlackSteps): the run upstream has ended, and samples a best
  // effort link lost at its very end are not waited for (logged once). A writer that leaves
  // earlier (a process that died) is not an end: its readers find it stale, as before.
  bool UpstreamEnded() const;
  static constexpr std::int64_t kEndSlackSteps = 50;
  // The QoS deadline of a per-step topic: realtime, from the control period (or the status
  // rate: sim::topology::DeadlineS); 0 in lockstep (the XML's).
  double StepDeadlineS(const std::string& topic) const {
    return lockstep() ? 0.0 : sim::topology::DeadlineS(scenario(), topic);
  }

  const std::vector<std::unique_ptr<InputBase>>& inputs() const { return inputs_; }

  // What the outputs of one step carry beside the role's samples: the publish time of the
  // state a command answers, the vessel sample its status was computed with, the command's
  // stamp for its status.
  struct EmitContext {
    std::int64_t state_publish_steady_ns = 0;
    std::int64_t vessel_seq = -1;
    std::optional<msg::StepStamp> command_stamp;
  };
  using EmitFn = std::function<void(const sim::StepSamples&, EmitContext&)>;
  struct OutputEntry {
    std::string topic;
    const dds::WriterCounters* counters;
    int readers;
    std::function<bool(double)> wait_for_acks;
    EmitFn emit;
  };
  template <typename Sample>
  static EmitFn Emitter(dds::SampleWriter<Sample>* w) {
    return [w](const sim::StepSamples& s, EmitContext& ctx) {
      Sample m;
      if (!dds::FromStep(s, m)) return;
      if constexpr (std::is_same_v<Sample, msg::ControlCommand>) {
        m.state_publish_steady_ns(ctx.state_publish_steady_ns);
      }
      if constexpr (std::is_same_v<Sample, msg::LandingStatus>) {
        if (ctx.command_stamp) m.stamp(*ctx.command_stamp);
        m.vessel_seq(static_cast<std::uint64_t>(std::max<std::int64_t>(ctx.vessel_seq, 0)));
      }
      w->Publish(m);
      if constexpr (std::is_same_v<Sample, msg::ControlCommand>) ctx.command_stamp = m.stamp();
    };
  }
  const std::vector<OutputEntry>& outputs() const { return outputs_; }

 private:
  bool lockstep() const { return mode_ == sim::TimingMode::kLockstep; }
  const sim::Scenario& scenario() const { return config_.scenario; }
  std::int64_t steps() const { return config_.scenario.ControlSteps(); }

  std::string name_;
  sim::TimingMode mode_;
  const config::ScenarioConfig& config_;
  const std::vector<config::FaultSpec>& faults_;
  dds::Transport& transport_;
  dds::Signal& signal_;
  bool with_recorder_, rejoin_;
  std::vector<std::unique_ptr<InputBase>> inputs_;
  std::vector<OutputEntry> outputs_;
  std::vector<std::shared_ptr<void>> writers_;
  mutable bool said_upstream_ended_ = false;
};

}  // namespace shipland::components
