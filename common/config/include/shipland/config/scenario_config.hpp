// Loading and validating a scenario file. Every refusal is a ConfigError whose message names
// the file, the line, the key path, the value and what is allowed.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "shipland/sim/scenario.hpp"
#include "shipland/sim/standby.hpp"
#include "shipland/sim/timing_mode.hpp"

namespace shipland::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using TimingMode = sim::TimingMode;
using sim::ToString;

struct TimingConfig {
  TimingMode mode = TimingMode::kLockstep;
  // How long a component waits for an input it has never heard from, or for the next step
  // of a stalled lockstep loop, before it gives up with an error.
  double startup_timeout_s = 10.0;
  // How long a component's loop checks for its next input before it blocks on a wake-up
  // (0: it blocks at once). A bounded spin saves the second wake-up of a hop where a core is
  // free for it; `shipland bench --waits spin:N` measures it (docs/monitoring.md, benchmarks).
  double spin_us = 0.0;
  // Where a step runs: on the thread that delivers its last input in lockstep, its trigger in
  // realtime (the middleware's: one wake-up a hop), or on the component's own loop, which a
  // delivery must then wake (timing.step_on). Unset: the listener in lockstep, the loop in
  // realtime. Measured on 2 cores (`shipland bench --waits`, configs/paper.yaml, 20 s): lockstep
  // 1 576-1 748 steps/s on the listener, 1 317-1 407 on the loop, 1 090-1 167 on the loop with a
  // 50 us spin; realtime state-to-command p50/p99 348/3 071 us on the listener, 353/1 235 on the
  // loop, and with DDS Security (encrypt) 78.6 ms with 392 deadline misses on the listener (the
  // receive thread decrypts, steps and encrypts in turn), 4.1 ms with none on the loop.
  enum class StepOn { kDefault, kLoop, kListener };
  StepOn step_on = StepOn::kDefault;
  // Lockstep: at most this many steps a second of wall time (0: as fast as the loop goes, 2 000
  // to 4 000 steps/s on 2 cores), each process starting step n no earlier than n steps of the
  // pace after its first. For a run that something beside it acts on by the wall clock (a test's
  // stall or kill, a person watching), so that how far the run has got does not depend on the
  // machine's speed. A paced process steps on its own loop (timing.step_on is not used).
  double lockstep_max_rate_hz = 0.0;
};

TimingMode ParseTimingMode(const std::string& text);  // throws ConfigError

// Where the ship side's motion comes from (scenario key vessel.source; absent: the model).
struct VesselSourceConfig {
  // kRos2Topic: live, a ROS 2 topic of nav_msgs/msg/Odometry (realtime only).
  enum class Kind { kSim, kReplay, kRos2Topic };
  Kind kind = Kind::kSim;
  std::string file;  // replay: a shipland recording (.sqlite), an MCAP file or a CSV motion log
  std::string interpolation = "hermite";  // linear | hermite
  std::string end = "stop";               // stop | hold | loop, past the end of the stream
  double rate = 1.0;                      // realtime: stream seconds per run second; 0 = unpaced
  double start_s = 0.0;                   // stream time at run time 0
  double end_s = -1.0;     // stream time where the stream ends (< 0: its last sample)
  double max_gap_s = 1.0;  // CSV: a longer step between rows is refused
  std::string topic;       // MCAP: the topic to replay (empty: its only replayable one);
                           // ros2_topic: the ROS 2 topic ("/ship/odom", on the wire rt/ship/odom)
  double max_age_s = 0.5;  // ros2_topic: older than this, the stream has no sample (ends the run)
  // replay: measured (the log is what a ship's sensor gave: the air side receives its samples
  // as they are, held, latency_s late, and the plant's deck is the log smoothed, zero-phase,
  // at smoothing_hz) or clean (the log is the deck: interpolated for both, as before).
  // A shipland recording that carries its sensor's error replays as it was recorded.
  std::string noise = "measured";
  double latency_s = 0.05;    // measured: from a sample's time to its delivery to the air side
  double smoothing_hz = 0.5;  // measured: the plant's deck, the log low-passed at this
};

// Metrics for existing dashboards (scenario key monitoring; off unless a port is given).
struct MonitoringConfig {
  int metrics_port = 0;                    // Prometheus text format on /metrics; 0 = off
  std::string metrics_bind = "127.0.0.1";  // address to listen on (0.0.0.0: every interface)
};

// Opt-in real-time scheduling of one component (scenario key realtime.components[], by name),
// applied by the component before it creates its DDS participant, so that the middleware's
// threads inherit it (components/runtime/src/realtime.cpp; README, "Real-time settings").
struct RealtimeSchedConfig {
  int priority = 0;          // SCHED_FIFO priority 1-99; 0: the default scheduler
  std::vector<int> cpus;     // CPU affinity; empty: every CPU
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE), with the heap kept mapped
  int prefault_kib = 0;      // stack and heap touched before the loop (page faults taken now)
  bool any() const { return priority > 0 || !cpus.empty() || lock_memory || prefault_kib > 0; }
};
struct RealtimeConfig {
  std::map<std::string, RealtimeSchedConfig> components;  // by component name
  // What a refused setting (no privilege, no such CPU) does: fail (exit 1) or continue with a
  // warning (best effort).
  bool best_effort = false;
  const RealtimeSchedConfig* For(const std::string& component) const {
    const auto it = components.find(component);
    return it == components.end() ? nullptr : &it->second;
  }
};

// One fault of a declarative schedule (scenario key `faults:`, or `shipland launch --faults
// FILE`): what happens, to whom, when (run time in s: simulated time, which realtime keeps
// with the wall clock) and for how long. docs/failsafe.md lists the kinds.
struct FaultSpec {
  enum class Kind { kFreeze, kKill, kDrop, kDelay, kCorrupt, kSecondWriter };
  Kind kind = Kind::kFreeze;
  double at_s = 0.0;
  double duration_s = 0.0;  // freeze, drop, delay, corrupt, second_writer
  std::string target;       // freeze, kill: a component
  std::string topic;        // drop, delay, corrupt, second_writer: a per-step topic's name
  std::string field;        // corrupt: the field set to NaN
  double delay_s = 0.0;     // delay: how late each sample is published
  std::string where;        // file:line, for messages
  // True while the fault acts on samples of simulated time t (topic faults).
  bool Covers(double t) const { return t >= at_s && t < at_s + duration_s; }
  std::string Describe() const;  // "freeze vessel_motion at 5 s for 2 s"
};
const char* ToString(FaultSpec::Kind k);
// The kind a name gives ("freeze" ... "second_writer"), or nothing.
std::optional<FaultSpec::Kind> FaultKindFromString(const std::string& name);
// drop, delay and corrupt act on a topic's samples of their scheduled times (the writer applies
// them); the others on a process.
bool ActsOnSamples(FaultSpec::Kind k);

struct ScenarioConfig {
  std::string source;  // the file it came from
  // FNV-1a 64 of the scenario's bytes as read, in hex: the processes of one run report it in
  // ComponentStatus, so that a run whose hosts read different files is caught.
  std::string digest;
  sim::Scenario scenario;
  // standby: a run setting, which no role sees (sim/standby.hpp).
  sim::StandbySettings standby;
  // The failover time of standby:, resolved (its failover_s, or its default).
  double FailoverS() const {
    return standby.FailoverS(scenario.failsafe, scenario.sim.control_dt_s);
  }
  TimingConfig timing;
  VesselSourceConfig vessel_source;
  MonitoringConfig monitoring;
  RealtimeConfig realtime;
  std::vector<FaultSpec> faults;  // in time order
  // Conditions that the paper's theory asks for but its own scenario does not meet
  // (Theorem 1, docs/modelling.md M6): reported, not refused.
  std::vector<std::string> warnings;
};

// The components that may run a standby (standby.components, launch --standby).
const std::vector<std::string>& StandbyCapable();
// "landing_controller,disturbance_observer" as a list of components that may run a standby;
// throws ConfigError naming an unknown or repeated one and what is allowed (where: "--standby").
std::vector<std::string> ParseStandbyList(const std::string& text, const std::string& where);
// Checks a scenario's standby: against its timing mode and vessel source; throws ConfigError
// (where: the file or option that asked for it).
void CheckStandby(const ScenarioConfig& c, const std::string& where);

// The digest of ScenarioConfig::digest for a text: 16 hex digits.
std::string ScenarioDigest(const std::string& text);

// Reads and validates a scenario file. Throws ConfigError.
ScenarioConfig LoadScenarioFile(const std::string& path);

// What a command line puts in place of a scenario's keys, as its options give it (empty or 0:
// not given): --mode for timing.mode, --startup-timeout for timing.startup_timeout_s, --standby
// for standby.components, --restart for standby.restart.
struct Overrides {
  std::string mode;
  double startup_timeout_s = 0.0;
  std::string standby, restart;
};
// The overrides into c as typed values, resolved once here for every command and process;
// throws ConfigError naming the option and what it allows. The standby is checked afterwards
// (CheckStandby), against the mode the run has.
void ApplyOverrides(ScenarioConfig& c, const Overrides& o);
// LoadScenarioFile, then ApplyOverrides.
ScenarioConfig LoadScenarioFile(const std::string& path, const Overrides& o);
// A fault schedule file: a mapping with one key, `faults:`, a list as in a scenario. Throws
// ConfigError with file:line for anything that is not a fault shipland can apply.
std::vector<FaultSpec> LoadFaultsFile(const std::string& path);
// The same from YAML text; `source` names it in messages.
ScenarioConfig LoadScenarioText(const std::string& yaml, const std::string& source);

// While one lives, every key path the readers of this thread look for (present or not, a
// list's items as `name[]`) is collected: what a file may hold, for the reference of every
// scenario key in docs/scenario.md, which a test holds to the reader.
class KnownKeys {
 public:
  KnownKeys();
  ~KnownKeys();
  KnownKeys(const KnownKeys&) = delete;
  KnownKeys& operator=(const KnownKeys&) = delete;
  const std::set<std::string>& keys() const { return keys_; }

 private:
  std::set<std::string> keys_;
  std::set<std::string>* previous_;
};

}  // namespace shipland::config
