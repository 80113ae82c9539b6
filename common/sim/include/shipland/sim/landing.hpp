// The phases of a landing (docs/modelling.md L5): hold over the deck, descend, the final
// descent, touchdown, and the wave-off that climbs back to the hold when a failsafe acts during
// a descent; each phase gives the law its relative altitude reference with its derivatives.
// Part of the controller role (sim/roles.hpp), for `shipland sim` and the process alike.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "shipland/core/descent.hpp"
#include "shipland/sim/deck_window.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/inline_text.hpp"
#include "shipland/sim/role_params.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

// LandingStatus.landing_phase; kNone where the scenario has no landing (the paper's constant
// reference).
enum class LandingPhase : std::uint8_t {
  kNone = 0,
  kHold = 1,
  kDescend = 2,
  kFinal = 3,
  kTouchdown = 4,
  kWaveOff = 5,
};
const char* ToString(LandingPhase p);
inline constexpr int kLandingPhases = 6;

struct PhaseTransition {
  double t_s = 0.0;
  LandingPhase from = LandingPhase::kNone, to = LandingPhase::kNone;
  InlineText cause;  // held inline: a transition in the step allocates nothing
};

// landing.window: the final descent, from final_height_m at rest down through the touchdown
// height (descent speed lowered where the height is too short to reach it; ParameterError
// "landing.final_height_m: ..." where it is not above the touchdown height by enough, or not
// below the hold).
core::DescentParams FinalDescentParams(const LandingSettings& p);

class LandingGuidance {
 public:
  // s.landing must be on (its descent is checked by core::DescentProfile).
  explicit LandingGuidance(const Scenario& s);
  // The same from the controller's parameters (its landing, steps and sensor latency).
  explicit LandingGuidance(const ControllerRoleParams& p);
  void Reset();
  // The phase at step time t_s, from the failsafe's mode, whether the plant reports the gear on
  // the deck, and the relative altitude z_e now (where a wave-off's climb begins): HOLD until
  // the descent is due (landing.descent_start_s, later retry_after_s after a wave-off) with the
  // ladder TRACKING; DESCEND; FINAL once the reference is below landing.final_height_m;
  // WAVE_OFF when the ladder leaves TRACKING during either, climbing from where the quadrotor
  // is once TRACKING is back, then HOLD; TOUCHDOWN once on the deck, for good. A failsafe
  // always wins: its own law flies whatever the phase.
  // With landing.window the descent stops at final_height_m and waits there until the deck
  // forecast is within landing.window.margin of every limit over the final descent's touchdown
  // time (+- spread_s), then FINAL follows the final descent from there; a forecast that leaves
  // the limits before touchdown (more than commit_s before it) is a wave-off.
  std::optional<PhaseTransition> Update(double t_s, FlightMode mode, bool on_deck, double z_e);
  // landing.window: the deck as the air side receives it, at t_s on the step clock.
  void AddDeck(double t_s, const core::VesselKinematics& v, const core::DeckAttitude& deck);
  // landing.window: the forecast deck a final descent begun at now_s would touch down on (its
  // duration to a whole control step).
  DeckForecast TouchdownForecast(double now_s) const;
  // The final descent's duration, from final_height_m (at rest) to the touchdown height.
  double final_duration_s() const { return final_ ? final_->TouchdownTime() : 0.0; }
  LandingPhase phase() const { return phase_; }
  // The relative altitude reference of the phase at t_s.
  core::DescentPoint ReferenceAt(double t_s) const;
  std::int64_t wave_offs() const { return wave_offs_; }
  std::int64_t descents() const { return descents_; }
  // The phase machine and the deck window (sim/role_state.cpp); times are simulated.
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r);

 private:
  LandingSettings p_;
  core::DescentProfile descent_;
  // landing.window: the descent to final_height_m (a raised cosine over approach_s_), the final
  // descent from there, and the forecast.
  std::optional<core::DescentProfile> final_;
  double approach_s_ = 0.0;
  std::optional<DeckWindow> window_;
  double final_t0_s_ = 0.0;  // when the final descent began
  double record_horizon_s_ = 0.0;
  std::optional<PhaseTransition> WindowUpdate(double t_s);  // TRACKING, DESCEND or FINAL
  core::DescentPoint Approach(double tau_s) const;
  LandingPhase phase_ = LandingPhase::kHold;
  double descent_t0_s_ = 0.0;    // when the current descent began
  double next_descent_s_ = 0.0;  // HOLD: when the next may begin
  // WAVE_OFF: the climb back to the hold, once begun (a raised cosine from z0 over T).
  bool climbing_ = false;
  double climb_t0_s_ = 0.0, climb_z0_m_ = 0.0, climb_T_s_ = 0.0;
  std::int64_t wave_offs_ = 0, descents_ = 0;
};

}  // namespace shipland::sim
