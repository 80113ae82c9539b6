// When a reader of a topic whose writer runs a standby changes over from one instance to the
// other, as a rule on times alone (no samples, no middleware): the settings (StandbyRule, from
// the scenario) and the two decisions StepGate takes on them, so that each is tested on
// constructed timelines (tests/unit/test_standby.cpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "shipland/sim/scenario.hpp"
#include "shipland/sim/standby.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::dds {

// How far a sample's seq may run ahead. Every rule refuses a seq past the horizon, a repeated
// one and one that goes backwards.
enum class StepRule {
  kLockstep,  // each writer publishes every step in order: the next seq is the previous + 1
  // the writers are paced on real time and the reader exists before the run starts: step
  // seq's time may not be further ahead of the time since the reader was created than
  // failsafe.envelope.seq_lead_steps (a consumer that fell behind may jump to the newest)
  kRealtime,
  kAny,  // a reader that may join a run late (a recorder, a launch): no bound from time
};

// Where a topic's writer runs a standby (sim::StandbySettings): how many instances write it and
// when a reader changes over.
struct StandbyRule {
  int instances = 1;                      // 1: no standby
  std::int64_t failover_ns = 10'000'000;  // one deadline
  std::int64_t grace_ns = 2'000'000'000;  // the first instance never heard: the others' wait
  // How long an instance's writer is silent before a new writer may take it (a restarted
  // process rejoining): one failover time of the consumers, whatever this reader's own rule.
  std::int64_t rejoin_ns = 10'000'000;
  // The rule of topic's writer in a run of scenario s with standby settings st (1 instance for
  // a topic the topology lacks).
  static StandbyRule Of(const sim::Scenario& s, const sim::StandbySettings& st,
                        const std::string& topic) {
    StandbyRule r;
    for (const auto& t : sim::topology::Topics()) {
      if (t.name == topic && st.Has(t.writer)) r.instances = 2;
    }
    const double failover_s = st.FailoverS(s.failsafe, s.sim.control_dt_s);
    r.failover_ns = static_cast<std::int64_t>(failover_s * 1e9);
    r.rejoin_ns = r.failover_ns;
    r.grace_ns = static_cast<std::int64_t>(st.startup_grace_s * 1e9);
    r.kept = std::max<std::size_t>(
        kMinKept, static_cast<std::size_t>(2.0 * failover_s / s.sim.control_dt_s) + 1);
    return r;
  }
  // The recorder's: its reader is reliable and receives every sample of both instances, a
  // writer's repaired ones late under load (a 10 ms rule had it change over and back several
  // times a second in a loaded run while no consumer did): it changes over after 20 failover
  // times, at least 0.25 s, and keeps the steps of twice that at the control rate; in lockstep,
  // where steps go as fast as the processes can, kLockstepKept of them.
  static StandbyRule ForRecorder(const sim::Scenario& s, const sim::StandbySettings& st,
                                 const std::string& topic, bool lockstep) {
    StandbyRule r = Of(s, st, topic);
    r.failover_ns = std::max<std::int64_t>(20 * r.failover_ns, 250'000'000);
    r.kept = std::max<std::size_t>(
        r.kept, static_cast<std::size_t>(2.0 * static_cast<double>(r.failover_ns) * 1e-9 /
                                         s.sim.control_dt_s) +
                    1);
    if (lockstep) r.kept = std::max(r.kept, kLockstepKept);
    return r;
  }
  // A distributed lockstep run here steps at 2-4 kHz (configs/paper.yaml's 12 s with two
  // standbys in about 6 s with the suite beside it): 534 steps came in the 0.25 s after a kill,
  // and with the 501 kept for realtime the recorder lost them. 8 192 serve up to 32 kHz.
  static constexpr std::size_t kLockstepKept = 8192;
  // How many of the other instance's steps a reader keeps for a failover: two failover times
  // of steps, and more than the vessel's lead (its writer runs furthest ahead).
  static constexpr std::size_t kMinKept = 4 * sim::topology::kVesselLead;
  std::size_t kept = kMinKept;
};

// What a change-over is decided on, on the reader's steady clock (ns; -1: never).
struct FailoverTimes {
  std::int64_t now_ns = 0;
  // When the other instance's oldest kept step after the last one delivered arrived (-1: the
  // other has sent none): the instance in use has not sent that step for as long.
  std::int64_t other_waiting_since_ns = -1;
  // When the instance in use last sent a valid sample (-1: never heard).
  std::int64_t active_last_valid_ns = -1;
};
// How long the instance in use has been silent, where that makes the change-over due: a step
// of the other has waited longer than the failover time (the startup grace where the instance
// in use was never heard), and the instance in use has sent nothing valid for as long. Per step,
// not since the last sample: a stall of both (upstream, or the machine) is no reason to change
// over. None where it is not due.
inline std::optional<std::int64_t> FailoverDue(const StandbyRule& rule, const FailoverTimes& t) {
  if (t.other_waiting_since_ns < 0) return std::nullopt;
  const std::int64_t waited_ns = t.now_ns - t.other_waiting_since_ns;
  const bool heard = t.active_last_valid_ns >= 0;
  if (waited_ns <= (heard ? rule.failover_ns : rule.grace_ns)) return std::nullopt;
  // (A late joiner is served each writer's history in a burst of its own: the other's may
  // come first.)
  if (heard && t.now_ns - t.active_last_valid_ns <= rule.failover_ns) return std::nullopt;
  return heard ? t.now_ns - t.active_last_valid_ns : waited_ns;
}
// A new writer may take an instance whose locked writer last sent a valid sample at
// last_valid_ns (-1: never) when one of the new writer's arrives at receive_ns: where the
// locked one has been silent for longer than the rejoin time (its process died and the launch
// started it again). A live instance's lock is never taken. How long it was silent, or none.
inline std::optional<std::int64_t> RejoinTakes(const StandbyRule& rule, std::int64_t receive_ns,
                                               std::int64_t last_valid_ns) {
  if (rule.instances < 2 || last_valid_ns < 0) return std::nullopt;
  const std::int64_t silent_ns = receive_ns - last_valid_ns;
  if (silent_ns <= rule.rejoin_ns) return std::nullopt;
  return silent_ns;
}

}  // namespace shipland::dds
