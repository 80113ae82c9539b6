// The state transfer of a restarted process that rejoins as its component's standby
// (docs/standby.md, "Restart and rejoin"). Every instance of a component in standby.restart
// offers its role's state (sim/roles.hpp Save) on RoleState every standby.state_period_s of
// steps; a process started with --rejoin takes the newest state of the other instance that
// passes CheckRoleState and restores its role from it before its first step, and publishes
// nothing until then. A state more than two periods behind the newest input the process holds
// is not taken (a newer one is coming), so the rejoined role is hot within that bound.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/core/state_io.hpp"
#include "shipland/dds/transport.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::components {

// Why a RoleState cannot be taken by `component`'s instance `own` (another instance's, this
// build, this scenario, a step of the horizon, a digest that matches its bytes), or empty.
std::string CheckRoleState(const msg::RoleState& m, const std::string& component, int own,
                           const std::string& scenario_digest, std::int64_t steps);
// FNV-1a 32 of the state's bytes (RoleState.digest).
std::uint32_t StateDigest(const std::vector<std::uint8_t>& bytes);
// The build's version (RoleState.version).
const char* BuildVersion();

class StateTransfer {
 public:
  // lockstep: every time of a role is simulated (no clock shift). offers: this component restarts
  // (every instance offers its state); rejoin: this process waits for the other's before its first
  // step.
  StateTransfer(dds::Transport& t, std::string component, int instance, std::string digest,
                const sim::Scenario& s, bool lockstep, bool offers, bool rejoin);
  bool offers() const { return writer_ != nullptr; }
  bool rejoining() const { return rejoin_ && !restored_; }
  // The role whose state is offered and restored; set once, before the first step.
  void Bind(sim::Role& role) { role_ = &role; }
  bool bound() const { return role_ != nullptr; }
  // After step n: the role's state, where a period of steps has passed since the last.
  void Offer(std::int64_t n);
  // Waits until a state of the other instance can be taken (usable(its step): the process's
  // inputs go on from there), restores the role from it and returns its step; the first step
  // of the process is the next. Nothing after rejoin_timeout_s or once stop() is true (logged,
  // with the last refusal).
  std::optional<std::int64_t> Rejoin(const std::function<bool(std::int64_t)>& usable,
                                     const std::function<bool()>& stop);
  std::int64_t period_steps() const { return period_steps_; }
  // The first step published after Rejoin: logged once with the figures it returns
  // (rejoin_steps, rejoin_ms), or nothing.
  std::optional<std::pair<std::int64_t, double>> Hot(std::int64_t n);

 private:
  void Take(const msg::RoleState& m, std::int64_t receive_steady_ns);

  std::string component_;
  int instance_;
  std::string digest_;
  const sim::Scenario& s_;
  std::int64_t period_steps_;
  bool lockstep_;
  bool rejoin_;
  bool restored_ = false;
  bool hot_ = false;
  std::int64_t restored_step_ = -1;
  std::int64_t started_ns_;
  sim::Role* role_ = nullptr;
  std::int64_t last_offer_ = -1;
  core::StateWriter saved_;  // reused: an offer in the step allocates nothing after the first
  msg::RoleState offered_;
  std::unique_ptr<dds::SampleWriter<msg::RoleState>> writer_;
  std::unique_ptr<dds::SampleReader<msg::RoleState>> reader_;
  std::mutex mutex_;  // the newest acceptable state and the last refusal, from the tap
  std::optional<msg::RoleState> newest_;
  std::int64_t newest_receive_ns_ = 0;
  std::string refused_;
  std::uint64_t refusals_ = 0;
};

}  // namespace shipland::components
