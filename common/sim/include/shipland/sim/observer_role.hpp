// disturbance_observer's role (sim/role.hpp): the observer (13).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "shipland/core/observer.hpp"
#include "shipland/sim/air_deck.hpp"
#include "shipland/sim/role.hpp"

namespace shipland::sim {

// disturbance_observer: the observer (13) of the lumped disturbance D, off the critical path:
// once step k and its command are known it gives the estimate of step k and the part of the
// estimate of step k + 1 that they determine (EstimateSample.next), which the controller
// completes with e2 of step k + 1 (docs/modelling.md M12).
class ObserverRole final : public Role {
 public:
  explicit ObserverRole(const Scenario& s);
  explicit ObserverRole(ObserverRoleParams params);
  // The next Step starts afresh (z(0) = -L e2(0), D_hat(0) = 0).
  void Reset() override {
    started_ = false;
    last_U0_ = core::Vec4::Zero();
    last_k_ = -1;
    air_deck_.Reset();
  }
  // Step k: the estimate from the states of step k, integrated over a control period with U0
  // of the command of step k - 1 (the newest finite one; zero before any), and the prediction
  // of step k + 1 under the command of step k (the newest finite one).
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  // The estimate at step k from the relative state of step k. The first step after Reset
  // starts the observer there; every later one integrates (13) over dt_s with U0_prev, the
  // unsaturated command held over that interval. next is then predicted over a control period
  // under U0_next, the command of step k (named next_command_k).
  EstimateSample Step(std::int64_t k, const core::RelativeState& rel, const core::Vec4& U0_prev,
                      double dt_s, const core::Vec4& U0_next, std::int64_t next_command_k);
  // The same from the two vehicles' samples: the relative model (7)-(9) first.
  EstimateSample Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                      const core::Vec4& U0_prev, double dt_s, const core::Vec4& U0_next,
                      std::int64_t next_command_k);
  // Realtime, on a command (the trigger) with the state of its step: StepRealtime of that state
  // with the command it names as held (the history's, else the newest) and the command's U0.
  bool StepLive(const LiveSamples& in, LiveOut& out) override;
  // The last state waits a failsafe.plant_command_timeout_s for its command (then the
  // controller is gone).
  double EndWaitS() const override;
  std::string Describe() const override;
  void Save(core::StateWriter& w) const override;
  void Restore(core::StateReader& r, double clock_shift_s) override;

 private:
  // The input of (13) a command gives: its U0, or with controller.anti_windup its U as applied.
  core::Vec4 InputOf(const core::ControlOutput& c) const { return p_.anti_windup ? c.U : c.U0; }
  // The unsaturated command the observer assumes was held over the step that led to q: the
  // command q names (held, where that sample is at hand; else the newest there is); hover
  // where q was reached under the vehicle's own hold (the command is not what was applied)
  // or before any command.
  core::Vec4 AssumedU0(const QuadrotorSample& q, const core::Vec4* held_U0,
                       const core::Vec4* newest_U0) const;
  // Realtime, on each command as it arrives (it names the state q it answers): the estimate
  // of q over the steps since the previous state stepped, with U0_prev the command the plant
  // held into q (AssumedU0), and the prediction of the next step under the command's U0_next;
  // nothing for a state that repeats or precedes the last one stepped.
  std::optional<EstimateSample> StepRealtime(const QuadrotorSample& q,
                                             const core::VesselKinematics& v,
                                             const core::Vec4& U0_prev, const core::Vec4& U0_next,
                                             std::int64_t next_command_k);
  ObserverRoleParams p_;
  core::DisturbanceObserver observer_;
  AirDeck air_deck_;  // vessel.estimator
  bool started_ = false;
  std::int64_t last_k_ = -1;  // the last state stepped
  core::Vec4 last_U0_ = core::Vec4::Zero();
};

}  // namespace shipland::sim
