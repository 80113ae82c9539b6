// The topology of the landing system, declared once: the roles, the topics, who writes and
// who reads each of them in each timing mode. The component runtime derives its reader counts,
// its wake-ups and its lockstep wait conditions from this table; the launcher, the monitor and
// the deployment loader take the component names from it; a test checks the README's process
// table against ProcessTableMarkdown().
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "shipland/sim/timing_mode.hpp"

namespace shipland::sim {
struct Scenario;
struct StandbySettings;
}  // namespace shipland::sim

namespace shipland::sim::topology {

using Mode = TimingMode;

inline constexpr const char* kVesselState = "shipland/vessel_state";
inline constexpr const char* kQuadrotorState = "shipland/quadrotor_state";
inline constexpr const char* kDisturbanceEstimate = "shipland/disturbance_estimate";
inline constexpr const char* kControlCommand = "shipland/control_command";
inline constexpr const char* kLandingStatus = "shipland/landing_status";
inline constexpr const char* kComponentStatus = "shipland/component_status";
// The launch's record of the faults it applied (FaultEvent): not a role's topic.
inline constexpr const char* kFaultEvent = "shipland/fault_event";
// The plant's touchdown (Touchdown), once a run where the scenario has quadrotor.gear: an event
// for the recorder and the monitor, not a per-step topic.
inline constexpr const char* kTouchdown = "shipland/touchdown";
// The roles' state for a restarted process rejoining as the standby (RoleState): not a
// per-step topic, not recorded.
inline constexpr const char* kRoleState = "shipland/role_state";
// The recording's tables of simulation truth, which the state samples carry (one sample a step
// where there were two): not topics on the wire, the names of their tables' sources.
inline constexpr const char* kVesselTruth = "shipland/truth/vessel";
inline constexpr const char* kQuadrotorTruth = "shipland/truth/quadrotor";

inline constexpr const char* kVesselMotion = "vessel_motion";
inline constexpr const char* kQuadrotorPlant = "quadrotor_plant";
inline constexpr const char* kDisturbanceObserver = "disturbance_observer";
inline constexpr const char* kLandingController = "landing_controller";
// Not a role: it reads every per-step topic and writes nothing the loop needs.
inline constexpr const char* kRecorder = "recorder";
// The tools that join a domain beside the components, each under an identity of its own (its
// DDS Security credentials, its permissions): the launch, the monitor, the bench.
inline constexpr const char* kLaunchTool = "launch";
inline constexpr const char* kMonitorTool = "monitor";
inline constexpr const char* kBenchTool = "bench";

// Lockstep: how many steps the vessel may run ahead of the loop (its motion does not depend
// on the quadrotor). Every lockstep reader keeps the samples of this many steps and more by
// step number (components/runtime), and the lockstep writers keep all (configs/qos).
inline constexpr int kVesselLead = 32;

struct RoleSpec {
  const char* name;
  const char* side;  // "ship" or "air"
  const char* summary;
  // Realtime: a paced role steps on its own steady clock; the others step on their trigger.
  bool paced_in_realtime;
  // Realtime, a role that is not paced: the topic of the states its steps answer, whose last
  // sample ends its run.
  const char* answers = nullptr;
};

struct TopicSpec {
  const char* name;
  const char* type;  // the IDL type
  const char* writer;
};

// Realtime: which sample of an input a step of its reader is given.
enum class Pick : std::uint8_t {
  kNewest,         // the newest valid one
  kEach,           // the trigger: each sample, in order, makes one step
  kNewestOfBatch,  // the trigger: the newest of those come since the last step (the older
                   // ones are passed over: the plant holds only the newest command)
  kSameStep,       // the sample of the trigger's step: the trigger waits for it, and its
                   // arrival wakes the loop as the trigger's does (the observer's state)
  kStepBefore,     // the sample of the step before the trigger's, else the newest (the
                   // controller's estimate: the observer's prediction of this step)
};

// One role reading one topic.
struct InputSpec {
  const char* topic;
  const char* reader;
  bool lockstep;  // read in lockstep
  bool realtime;  // read in realtime
  // Lockstep: the reader's step n needs this input's sample n - lag (none while n - lag < 0).
  // A lag above 1 is a clock only (the vessel's lead): the role does not read the sample.
  int lag;
  // Realtime: which sample a step is given. A role that is not paced has one trigger (kEach or
  // kNewestOfBatch), whose samples make its steps; the other inputs are read alongside it.
  Pick pick;
  // Realtime: how many recent samples the reader keeps by step number, to find the one that
  // belongs to its trigger's step (0: the newest only).
  int history;
  const char* note;  // for the README's table, e.g. "lockstep only, as its clock"
  // Read only where the plant needs the ship: the scenario has quadrotor.gear (the gear meets
  // the deck), disturbance.airwake (the wake follows the ship) or a wind over the deck; no
  // other run pays for them.
  bool ship_only = false;
  // The input's samples answer a state of the reader's (ControlCommand): the latency from that
  // state's publish to the sample's receipt is a figure of the reader (state_to_command_*).
  bool round_trip = false;

  bool trigger() const { return pick == Pick::kEach || pick == Pick::kNewestOfBatch; }
  // Realtime: a sample of this input wakes the reader's loop (its trigger's, and one that may
  // complete a step the trigger began).
  bool wakes() const { return trigger() || pick == Pick::kSameStep; }
};
// Whether a run of scenario s reads input i in mode (s null: any run that may, as the
// permissions and the README's table count them).
bool Reads(const InputSpec& i, Mode mode, const Scenario* s);

const std::vector<RoleSpec>& Roles();
const std::vector<TopicSpec>& Topics();
const std::vector<InputSpec>& Inputs();

// Throws std::invalid_argument naming the unknown role or topic.
const RoleSpec& Role(const std::string& name);
const TopicSpec& Topic(const std::string& name);
// The role names, in the order of the loop (vessel_motion first).
std::vector<std::string> RoleNames();
// The roles in the order one step runs them: each after the writers of the inputs it reads of
// the same step (lag 0, in lockstep). Throws std::logic_error for a cycle.
std::vector<std::string> StepOrder();
// What a role reads in a mode in a run of scenario s (Reads), in declaration order.
std::vector<InputSpec> InputsOf(const std::string& role, Mode mode, const Scenario* s);
// The topics a role writes.
std::vector<TopicSpec> OutputsOf(const std::string& role);
// The roles that read a topic in a mode in a run of scenario s (the recorder not counted).
// A reader with a standby (standby, where given) reads it twice.
int ReaderCount(const std::string& topic, Mode mode, const Scenario* s,
                const StandbySettings* standby = nullptr);
// Whether role reads topic in mode in a run of scenario s (nullptr if not).
const InputSpec* FindInput(const std::string& role, const std::string& topic, Mode mode,
                           const Scenario* s);

// The topic whose samples carry the rows of a recording's table of that topic: a truth table's
// are its state's (kVesselTruth: kVesselState); any other table's, its own.
std::string CarrierOf(const std::string& table_topic);

// The deadline of a per-step topic in a realtime run of scenario s: the control period's
// (StepDeadlineS, sim/failsafe.hpp), and for LandingStatus at timing.status_rate_hz the same
// number of its own periods where that is longer.
double DeadlineS(const Scenario& s, const std::string& topic);

// The role that writes a topic as a reader names it (with or without the ROS 2 prefix), or
// empty for a name that is none of the topology's topics.
std::string WriterOf(const std::string& topic);

// A process of a run as the launch, the monitor and the fault schedule name it: a component's
// first instance by the component's name, its standby (instance 1, launch --standby) as
// "<name>#standby".
inline constexpr const char* kStandbySuffix = "#standby";
std::string InstanceName(const std::string& component, int instance);
// The component and the instance of such a name ("landing_controller#standby":
// landing_controller, 1).
std::pair<std::string, int> SplitInstanceName(const std::string& name);

// The README's "process | reads | writes" table, rows only, one per role.
std::string ProcessTableMarkdown();

}  // namespace shipland::sim::topology
