#include "shipland/sim/observer_role.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "shipland/core/checks.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

ObserverRole::ObserverRole(const Scenario& s) : ObserverRole(ObserverRoleParams::Of(s)) {}

ObserverRole::ObserverRole(ObserverRoleParams params)
    : p_(std::move(params)), observer_(p_.observer), air_deck_(p_.estimator) {}

EstimateSample ObserverRole::Step(std::int64_t k, const core::RelativeState& rel,
                                  const core::Vec4& U0_prev, double dt_s, const core::Vec4& U0_next,
                                  std::int64_t next_command_k) {
  if (!started_) {
    observer_.Reset(rel);
    started_ = true;
  } else {
    observer_.Update(rel, U0_prev, dt_s);  // (13)
  }
  last_k_ = k;
  EstimateSample e;
  e.k = k;
  e.t_s = StepTime(p_.sim, k);
  e.Dhat = observer_.Dhat();
  e.z = observer_.z();
  e.next = observer_.Predict(U0_next, p_.sim.control_dt_s);
  e.next_command_k = next_command_k;
  return e;
}

EstimateSample ObserverRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                  const core::Vec4& U0_prev, double dt_s, const core::Vec4& U0_next,
                                  std::int64_t next_command_k) {
  return Step(q.k, core::ComputeRelative(p_.quadrotor, q.state, v), U0_prev, dt_s, U0_next,
              next_command_k);
}

bool ObserverRole::Step(std::int64_t k, const StepSamples& in, StepSamples& out) {
  // last_U0_ is the command held into step k (the newest finite one): the plant keeps what it
  // holds when a command is not finite.
  const core::Vec4 U0_prev = k > 0 ? last_U0_ : core::Vec4::Zero();
  std::int64_t next_k = kNoCommand;
  if (in.command && in.command->finite()) {
    last_U0_ = InputOf(in.command->control);
    next_k = in.command->k;
  }
  const VesselSample& v = air_deck_.At(*in.vessel, in.quadrotor->k);
  out.estimate = Step(*in.quadrotor, v.kinematics, U0_prev, p_.sim.control_dt_s, last_U0_, next_k);
  return true;
}

core::Vec4 ObserverRole::AssumedU0(const QuadrotorSample& q, const core::Vec4* held_U0,
                                   const core::Vec4* newest_U0) const {
  if (q.command_k == kNoCommand || q.autopilot_hold) return HoverU(p_.quadrotor);
  if (held_U0 != nullptr) return *held_U0;
  if (newest_U0 != nullptr) return *newest_U0;  // not seen yet: the newest
  return HoverU(p_.quadrotor);
}

std::optional<EstimateSample> ObserverRole::StepRealtime(const QuadrotorSample& q,
                                                         const core::VesselKinematics& v,
                                                         const core::Vec4& U0_prev,
                                                         const core::Vec4& U0_next,
                                                         std::int64_t next_command_k) {
  if (started_ && q.k <= last_k_) return std::nullopt;
  // The steps' nominal length, as in lockstep (StepTime(k) - StepTime(k - 1) differs from it
  // by rounding), so that a prediction made at the step before is the estimate exactly.
  const double dt = static_cast<double>(q.k - last_k_) * p_.sim.control_dt_s;
  return Step(q, v, U0_prev, dt, U0_next, next_command_k);
}

// Realtime, on each command as it arrives with the state it answers (the trigger waits for it):
// the estimate of that state, with the command the plant held into it, and the prediction of
// the next step under the command.
bool ObserverRole::StepLive(const LiveSamples& in, LiveOut& out) {
  if (in.k < 0 || !in.in->command || !in.in->quadrotor || !in.in->vessel) return true;
  const QuadrotorSample& q = *in.in->quadrotor;
  const CommandSample& command = *in.in->command;
  StepSamples held, newest;
  const bool have_held = in.history != nullptr && q.command_k != kNoCommand &&
                         in.history->At(StepSlot::kCommand, q.command_k, held);
  const bool have_newest =
      in.history != nullptr &&
      in.history->At(StepSlot::kCommand, in.of(StepSlot::kCommand).view.newest_seq, newest);
  const core::Vec4 held_U0 = have_held ? InputOf(held.command->control) : core::Vec4::Zero();
  const core::Vec4 newest_U0 = have_newest ? InputOf(newest.command->control) : core::Vec4::Zero();
  const auto e =
      StepRealtime(q, air_deck_.At(*in.in->vessel, q.k).kinematics,
                   AssumedU0(q, have_held ? &held_U0 : nullptr, have_newest ? &newest_U0 : nullptr),
                   InputOf(command.control), command.k);
  out.Used(StepSlot::kCommand);
  if (!e) return true;  // a repeated or out-of-order state
  out.Used(StepSlot::kQuadrotor);
  out.Used(StepSlot::kVessel);
  StepSamples s;
  s.estimate = *e;
  out.Publish(s);
  return true;
}

double ObserverRole::EndWaitS() const {
  return p_.command_timeout_s;
}

std::string ObserverRole::Describe() const {
  const auto& L = p_.observer.L;
  char line[160];
  std::snprintf(line, sizeof line, ", L = [%g, %g, %g, %g]", L[0], L[1], L[2], L[3]);
  return line;
}

}  // namespace shipland::sim
