// quadrotor_plant's role (sim/role.hpp): the vehicle, its gear on the deck and, in realtime,
// its own hold when commands stop.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shipland/core/contact.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/sim/role.hpp"

namespace shipland::sim {

// quadrotor_plant: the 6-DOF model (1)-(3) with its disturbances, integrating the command it
// holds (zero-order hold) over each control period.
class QuadrotorPlantRole final : public Role {
 public:
  explicit QuadrotorPlantRole(const Scenario& s);
  explicit QuadrotorPlantRole(PlantRoleParams params);
  void Reset() override;
  // Step k: t_k-1 -> t_k with the command of step k - 1 (where it is finite; else the one held
  // before, as a vehicle keeps what it holds), then the state of step k.
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  // Realtime: state in.k published (where in.publish), then t_k -> t_k+1 with the newest
  // command while it is fresh, the vehicle's own hold once it is not (AdvanceWatched), the
  // gear meeting the newest deck.
  bool StepLive(const LiveSamples& in, LiveOut& out) override;
  // The touchdown (its figures and line, once), the hold engaging and releasing.
  void Report(RoleReport& report) override;
  // Realtime: autopilot_hold_engagements and autopilot_hold_steps.
  std::vector<std::pair<std::string, double>> Figures() const override;
  // The state is not finite: nothing is integrated on from it.
  std::string Fault() const override;
  std::string Describe() const override;
  QuadrotorSample Output(std::int64_t k) const;
  // t_k -> t_k+1 with input held; command_k names it (QuadrotorSample.command_k of step k+1),
  // autopilot_hold says the input is the vehicle's own hold (AutopilotHold).
  void Advance(std::int64_t k, const core::QuadrotorInput& input, std::int64_t command_k,
               bool autopilot_hold = false);
  // What the plant holds before any command: hover thrust at the initial attitude.
  core::QuadrotorInput HoverInput() const;
  // quadrotor.gear: the deck the gear meets from now on, extrapolated from this vessel sample
  // (VesselState as received: its truth is taken). Before the first, the gear meets nothing.
  // Realtime: as_of_s is the plant's own step time at which the sample arrived (the vessel
  // numbers its steps, and so its times, from its own start), from which it is extrapolated.
  void SeeDeck(const VesselSample& v, std::optional<double> as_of_s = std::nullopt);
  bool on_deck() const { return on_deck_; }
  const std::optional<TouchdownSample>& touchdown() const { return touchdown_; }
  // The stand-in autopilot's hold, its own failsafe when commands stop: thrust that holds
  // hold_altitude_m (the altitude where the hold engaged), corrected for tilt, and torques
  // that level the attitude and stop the yaw rate.
  core::QuadrotorInput AutopilotHold(double hold_altitude_m) const;
  double altitude_m() const { return plant_.state().p_E_m[2]; }
  // The state is finite (the plant never integrates on from a non-finite state).
  bool finite() const;

 private:
  // Realtime: the vehicle's own failsafe. Take() each new command as it arrives (received_s
  // on the caller's clock); AdvanceWatched(k, now_s) then integrates t_k -> t_k+1 with the
  // newest command while it is fresh, and with AutopilotHold at the altitude where the hold
  // engaged once it is older than failsafe.plant_command_timeout_s at now_s, or before the
  // first command (hover at the initial altitude). Commands that come back end the hold at
  // once. What changed is returned, for the log.
  struct Watch {
    enum class Change { kNone, kEngaged, kReleased };
    Change change = Change::kNone;
    bool hold = false;
    double command_age_s = 0.0;  // of the newest command at now_s
  };
  void Take(std::int64_t command_k, const core::QuadrotorInput& input, double received_s);
  Watch AdvanceWatched(std::int64_t k, double now_s);
  std::int64_t hold_engagements() const { return hold_engagements_; }
  std::int64_t hold_steps() const { return hold_steps_; }

  PlantRoleParams p_;
  core::QuadrotorPlant plant_;
  std::optional<core::RotorLag> lag_;  // quadrotor.rotor_lag
  std::int64_t command_k_ = kNoCommand;
  bool autopilot_hold_ = false;
  // The command watch (realtime).
  core::QuadrotorInput held_;
  std::int64_t held_k_ = kNoCommand;
  double held_at_s_ = 0.0;
  bool holding_ = false;
  double hold_altitude_m_ = 0.0;
  std::int64_t hold_engagements_ = 0, hold_steps_ = 0;
  // quadrotor.gear: the contact, the deck it meets, and the touchdown once it happened (the
  // motors are cut from then on).
  std::optional<core::GearContact> gear_;
  std::optional<core::DeckTrack> deck_;
  bool on_deck_ = false;
  std::optional<TouchdownSample> touchdown_;
  bool told_touchdown_ = false;
  // Realtime: the watch ran (StepLive), and what it did at the last step.
  bool watched_ = false;
  Watch watch_;
  std::int64_t advanced_k_ = -1;  // the last step integrated from (Advance)
  TouchdownSample TouchdownAt(std::int64_t k, double t_s, const core::QuadrotorState& x) const;
};

}  // namespace shipland::sim
