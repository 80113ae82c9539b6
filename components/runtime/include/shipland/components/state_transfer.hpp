// The state transfer of a restarted process that rejoins as its component's standby
// (docs/standby.md, "Restart and rejoin"). Every instance of a component in standby.restart
// offers its role's state (sim/roles.hpp Save) on RoleState every standby.state_period_s of
// steps; a process started with --rejoin takes the newest state of the other instance that
// passes CheckRoleState and restores its role from it before its first step, and publishes
// nothing until then. A state more than two periods behind the newest input the process holds
// is not taken (a newer one is coming), so the rejoined role is hot within that bound.
//
// The rejoiner's reader keeps the foreign-writer rule of every reader (docs/failsafe.md) per
// instance: the first writer of a state of an instance that passes the checks owns that
// instance's states until Fast DDS reports it gone, or until it has offered none for
// kOwnerSilentS; a state of another writer meanwhile is refused, naming both, so that a second
// process claiming the instance cannot hand the rejoiner a state (DDS Security, with an identity
// per instance, keeps out a process without the credentials).
#pragma once

#include "shipland/sim/standby.hpp"

#include <array>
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
  // How long the writer that owns an instance's states may offer none before another takes it.
  static constexpr double kOwnerSilentS = 2.0;

  // lockstep: every time of a role is simulated (no clock shift). offers: this component restarts
  // (every instance offers its state); rejoin: this process waits for the other's before its first
  // step.
  StateTransfer(dds::Transport& t, std::string component, int instance, std::string digest,
                const sim::Scenario& s, const sim::StandbySettings& standby, bool lockstep,
                bool offers, bool rejoin);
  bool offers() const { return writer_ != nullptr; }
  bool rejoining() const { return rejoin_ && !restored_; }
  // The role whose state is offered and restored; set once, before the first step.
  void Bind(sim::Role& role) { role_ = &role; }
  bool bound() const { return role_ != nullptr; }
  // After step n: the role's state, where a period of steps has passed since the last.
  void Offer(std::int64_t n);
  // Why a state of that step cannot be taken yet (the process's inputs do not go on from
  // there), or "".
  using Usable = std::function<std::string(std::int64_t)>;
  // Waits until a state of the other instance can be taken (usable), restores the role from it
  // and returns its step; the first step of the process is the next. Nothing after
  // rejoin_timeout_s or once stop() is true (logged, with the last state passed over or
  // refused).
  std::optional<std::int64_t> Rejoin(const Usable& usable, const std::function<bool()>& stop);
  std::int64_t period_steps() const { return period_steps_; }
  // The first step published after Rejoin: logged once with the figures it returns
  // (rejoin_steps, rejoin_ms), or nothing.
  std::optional<std::pair<std::int64_t, double>> Hot(std::int64_t n);

 private:
  class Gate;
  void Take(const msg::RoleState& m, std::int64_t receive_steady_ns);
  // The rule above for a state that passed the checks: why it is refused, or "" (it owns).
  std::string Claim(const dds::Received<msg::RoleState>& r);
  void Gone(const dds::WriterId& w);
  void Refuse(const std::string& why);
  struct Owner {
    bool held = false;
    dds::WriterId writer{};
    std::int64_t last_ns = 0;
  };

  std::string component_;
  int instance_;
  std::string digest_;
  const sim::Scenario& s_;
  std::int64_t period_steps_;
  double rejoin_timeout_s_;  // standby.rejoin_timeout_s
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
  std::array<Owner, 2> owners_{};  // by instance
};

}  // namespace shipland::components
