// A run setting, not a role's: which components run a standby instance and how their readers
// change over to it (config::ScenarioConfig::standby; the readers' rule dds/standby_rule.hpp,
// the restarts launch/ and components/runtime/state_transfer). No role sees it.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "shipland/sim/failsafe.hpp"

namespace shipland::sim {

// standby: (launch --standby, docs/standby.md): the components that run a second instance on
// the same inputs, whose samples every reader keeps and takes in place of the first's when that
// one falls silent.
struct StandbySettings {
  std::vector<std::string> components;  // of vessel_motion, disturbance_observer,
                                        // landing_controller
  // How long a reader goes without a valid sample of the instance it uses before it takes the
  // other's (one deadline); 0: failsafe.deadline_periods control periods.
  double failover_s = 0.0;
  // Before the first sample of the first instance has come, how long the other's must have
  // been coming before a reader takes it (a first instance that never started).
  double startup_grace_s = 2.0;
  // restart: the components whose process the launch starts again when it dies (on-failure;
  // each runs a standby): it rejoins as the standby from the other instance's RoleState.
  std::vector<std::string> restart;
  // How often every instance of a component in restart offers its role's state (RoleState);
  // a rejoining process takes none older than two periods behind its inputs.
  double state_period_s = 0.1;
  // How long a rejoining process waits for a state before it gives up (exit 1, with why).
  double rejoin_timeout_s = 10.0;
  bool Has(const std::string& component) const {
    return std::find(components.begin(), components.end(), component) != components.end();
  }
  bool Restarts(const std::string& component) const {
    return std::find(restart.begin(), restart.end(), component) != restart.end();
  }
  // The failover time, resolved: failover_s, or failsafe.deadline_periods control periods.
  double FailoverS(const FailsafeSettings& failsafe, double control_dt_s) const {
    return failover_s > 0.0 ? failover_s : failsafe.deadline_periods * control_dt_s;
  }
};

}  // namespace shipland::sim
