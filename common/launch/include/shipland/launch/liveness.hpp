// What the launch concludes from the components' ComponentStatus (the status aggregation of
// `shipland monitor`), as findings the supervisor acts on: never started, impersonated, silent,
// heard again; for another host's components, discovered, quiet, lost. Pure: every rule runs on
// constructed snapshots in the unit tests. A silence or a discovery is found once, until it
// ends.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "shipland/monitor/monitor.hpp"

namespace shipland::launch {

struct Finding {
  enum class Kind {
    kNeverStarted,   // a local component published no status within the startup time
    kImpersonated,   // a status under a local component's name from another process here
    kSilent,         // a local component stopped publishing its status (frozen, starved)
    kHeardAgain,     // after kSilent or kRemoteQuiet
    kNotDiscovered,  // another host's component not heard within the peer timeout
    kDiscovered,     // another host's component heard for the first time
    kRemoteQuiet,    // another host's component silent beyond the status timeout (the link?)
    kRemoteLost,     // ... and beyond the peer timeout
  };
  Kind kind;
  std::string component;
  double age_s = 0.0;  // of its last status
  int pid = 0;         // kImpersonated: the other process
  std::string host;    // kImpersonated: where it is
};

class LivenessJudge {
 public:
  struct Settings {
    double startup_s = 0.0;               // a local component's first status is due within this
    double status_timeout_s = 0.0;        // another host's is quiet after this
    double peer_timeout_s = 0.0;          // ... and lost after this, or never discovered
    std::vector<std::string> host_names;  // the names this host's statuses carry
  };
  explicit LivenessJudge(Settings s) : s_(std::move(s)) {}

  struct Local {
    std::string name;
    int pid = 0;
    bool silence_excused = false;  // frozen by the schedule, or just thawed
    int previous_pid = 0;          // restarted: the dead process's statuses are not impostors
  };
  // since_start_s: since the processes were started; judge_silence false while the launch
  // catches up after a stall of its own (its unread statuses are not the components' silence).
  std::vector<Finding> JudgeLocal(const monitor::Snapshot& s, const std::vector<Local>& children,
                                  double since_start_s, bool judge_silence);
  std::vector<Finding> JudgeRemote(const monitor::Snapshot& s,
                                   const std::vector<std::string>& remote, double since_start_s,
                                   bool judge_silence);

 private:
  Settings s_;
  std::set<std::string> silent_, discovered_;
};

}  // namespace shipland::launch
