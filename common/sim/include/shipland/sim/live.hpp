// A role's realtime face (Role::StepLive), beside its lockstep one (Role::Step): what a live
// step reads, where its outputs go, and what a step has to tell people and the monitor. The
// component runtime fills LiveSamples from the inputs the topology declares (each by its pick
// rule, sim/topology.hpp) and publishes what the role hands LiveOut; a test fills them itself.
// Nothing here allocates: a step reports in fixed buffers, and the sink formats them.
#pragma once

#include <array>
#include <cstdint>

#include "shipland/sim/failsafe.hpp"

namespace shipland::sim {

struct StepSamples;
enum class StepSlot;

// One declared input as a live step sees it.
struct LiveInput {
  InputView view;           // its freshness at the step (the failsafe ladder's)
  bool is_new = false;      // its sample was given to no earlier step
  double received_s = 0.0;  // when that sample arrived, on the steady clock
};

// A sample of an input by step, among the recent ones the input keeps (InputSpec::history).
class LiveHistory {
 public:
  virtual ~LiveHistory() = default;
  // Puts the sample of step k of the input in slot into its slot of `into`; false where it is
  // not held (lost, or older than the history).
  virtual bool At(StepSlot slot, std::int64_t k, StepSamples& into) const = 0;
};

// What one live step reads.
struct LiveSamples {
  // A paced role: the step due. A triggered role: the step of the trigger's sample, or -1 for
  // a tick with none (the ladder's clock alone).
  std::int64_t k = -1;
  double now_s = 0.0;                 // the steady clock, on which the views' ages are measured
  bool publish = true;                // a paced role: false for the steps a stall passes over
  const StepSamples* in = nullptr;    // each input's sample for the step, where one came
  std::array<LiveInput, 4> inputs{};  // by StepSlot (vessel, quadrotor, estimate, command)
  const LiveHistory* history = nullptr;
  const LiveInput& of(StepSlot slot) const { return inputs[static_cast<int>(slot)]; }
};

// What a step has to tell: a line for the log, a figure for the status (ComponentStatus).
enum class NoteLevel { kDebug, kInfo, kWarn, kError };
class RoleReport {
 public:
  virtual ~RoleReport() = default;
  virtual void Note(NoteLevel level, const char* text) = 0;
  // name with its unit ("touchdown_t_s"); the status carries it from now on.
  virtual void Figure(const char* name, double value) = 0;
  // Seconds since the loop began, on the steady clock (for the log lines).
  virtual double loop_s() const = 0;
};

// Where a live step's outputs go: each sample in out is published on its topic. Used says
// which input's sample the step used (its age at use is recorded, once a sample).
class LiveOut {
 public:
  virtual ~LiveOut() = default;
  virtual void Publish(const StepSamples& out) = 0;
  virtual void Used(StepSlot slot) = 0;
};

}  // namespace shipland::sim
