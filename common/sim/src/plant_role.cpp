#include "shipland/sim/plant_role.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "shipland/core/checks.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

QuadrotorPlantRole::QuadrotorPlantRole(const Scenario& s)
    : QuadrotorPlantRole(PlantRoleParams::Of(s)) {}

QuadrotorPlantRole::QuadrotorPlantRole(PlantRoleParams params)
    : p_(std::move(params)),
      plant_(p_.quadrotor, p_.quadrotor_disturbance, PlantStepsPerNoiseDraw(p_.sim), p_.sim.seed) {
  if (p_.gear.on) gear_.emplace(p_.gear.params, p_.quadrotor, p_.sim.plant_dt_s);
  if (p_.rotor_lag.on) lag_.emplace(p_.rotor_lag.params);
  plant_.SetAir(p_.wind.on ? std::optional<core::WindParams>(p_.wind.params) : std::nullopt,
                p_.drag.on ? std::optional<core::DragParams>(p_.drag.params) : std::nullopt,
                p_.sim.noise_dt_s);
  plant_.SetAirwake(
      p_.airwake.on ? std::optional<core::AirwakeParams>(p_.airwake.params) : std::nullopt,
      p_.sim.noise_dt_s);
  Reset();
}

core::DeckTrack DeckTrackOf(const VesselSample& v) {
  core::DeckTrack d;
  d.t0_s = v.t_s;
  d.x2_m = v.state.x2_m;
  d.y2_m = v.state.y2_m;
  d.z2_m = v.state.z2_m;
  d.psi2_rad = v.state.psi2_rad;
  d.u2_mps = v.state.u2_mps;
  d.v2_mps = v.state.v2_mps;
  d.w2_mps = v.state.w2_mps;
  d.r2_radps = v.state.r2_radps;
  d.heave_acc_mps2 = v.kinematics.heave_acc_mps2;
  d.roll_rad = v.deck.roll_rad;
  d.pitch_rad = v.deck.pitch_rad;
  d.roll_rate_radps = v.deck.roll_rate_radps;
  d.pitch_rate_radps = v.deck.pitch_rate_radps;
  return d;
}

std::string OutsideLimits(const TouchdownLimits& l, const TouchdownSample& t) {
  const struct {
    const char* name;
    double value, limit;
  } checks[] = {
      {"sink_speed_mps", t.sink_speed_mps, l.sink_speed_mps},
      {"miss_distance_m", t.miss_distance_m, l.miss_distance_m},
      {"deck_roll_deg", std::abs(t.deck_roll_rad) * 180.0 / M_PI, l.deck_roll_rad * 180.0 / M_PI},
      {"deck_pitch_deg", std::abs(t.deck_pitch_rad) * 180.0 / M_PI,
       l.deck_pitch_rad * 180.0 / M_PI},
      {"deck_heave_rate_mps", std::abs(t.deck_heave_rate_mps), l.deck_heave_rate_mps},
  };
  for (const auto& c : checks) {
    if (!(c.value <= c.limit)) {
      char b[96];
      std::snprintf(b, sizeof(b), "%s %.5g > %.5g", c.name, c.value, c.limit);
      return b;
    }
  }
  return "";
}

core::Vec3 LandingPointOf(const Scenario& s, const core::VesselState& v,
                          const core::DeckAttitude& deck) {
  const core::Mat3 R = core::BodyToEarth(core::Vec3(deck.roll_rad, deck.pitch_rad, v.psi2_rad));
  return core::Vec3(v.x2_m, v.y2_m, v.z2_m) +
         R * core::Vec3(s.landing.point_x_m, s.landing.point_y_m, 0.0);
}

void QuadrotorPlantRole::SeeDeck(const VesselSample& v, std::optional<double> as_of_s) {
  const bool air = AirFollowsShip(p_.wind, p_.airwake);
  if (!gear_ && !air) return;
  core::DeckTrack track = DeckTrackOf(TrueVessel(v));
  if (as_of_s) track.t0_s = *as_of_s;
  if (air) plant_.SetShip(track);
  if (gear_) deck_ = track;
}

TouchdownSample QuadrotorPlantRole::TouchdownAt(std::int64_t k, double t_s,
                                                const core::QuadrotorState& x) const {
  const core::DeckPose d = deck_->At(t_s);
  const double tau = t_s - deck_->t0_s;
  TouchdownSample td;
  td.k = k;
  td.t_s = t_s;
  const core::Vec3 v_E = core::BodyToEarth(x.eta_rad) * x.V_B_mps;
  td.sink_speed_mps = d.PointVelocity(x.p_E_m).z() - v_E.z();
  const core::Vec3 point = d.origin_E + d.R * core::Vec3(p_.point_x_m, p_.point_y_m, 0.0);
  td.miss_distance_m = std::hypot(x.p_E_m.x() - point.x(), x.p_E_m.y() - point.y());
  td.deck_roll_rad = deck_->roll_rad + deck_->roll_rate_radps * tau;
  td.deck_pitch_rad = deck_->pitch_rad + deck_->pitch_rate_radps * tau;
  td.deck_heave_rate_mps = d.velocity_E.z();
  td.roll_rad = x.eta_rad.x();
  td.pitch_rad = x.eta_rad.y();
  td.outside = OutsideLimits(p_.limits, td);
  return td;
}

void QuadrotorPlantRole::Reset() {
  core::QuadrotorState x = p_.quadrotor_initial;
  if (p_.above_waves) x.p_E_m.z() += p_.initial_deck_offset_m;
  plant_.Reset(x);
  if (lag_) lag_->Reset();
  command_k_ = kNoCommand;
  autopilot_hold_ = false;
  held_ = HoverInput();
  held_k_ = kNoCommand;
  held_at_s_ = 0.0;
  holding_ = false;
  hold_altitude_m_ = altitude_m();
  hold_engagements_ = hold_steps_ = 0;
  deck_.reset();
  on_deck_ = false;
  touchdown_.reset();
  told_touchdown_ = false;
  watched_ = false;
  watch_ = Watch{};
  advanced_k_ = -1;
}

bool QuadrotorPlantRole::Step(std::int64_t k, const StepSamples& in, StepSamples& out) {
  if (k > 0) {
    if (in.vessel) SeeDeck(*in.vessel);
    if (in.command && in.command->finite()) Take(in.command->k, in.command->input, 0.0);
    Advance(k - 1, held_, held_k_);
  }
  out.quadrotor = Output(k);
  return true;
}

void QuadrotorPlantRole::Take(std::int64_t command_k, const core::QuadrotorInput& input,
                              double received_s) {
  held_k_ = command_k;
  held_ = input;
  held_at_s_ = received_s;
}

QuadrotorPlantRole::Watch QuadrotorPlantRole::AdvanceWatched(std::int64_t k, double now_s) {
  Watch w;
  w.command_age_s = now_s - held_at_s_;
  w.hold = held_k_ == kNoCommand || w.command_age_s > p_.command_timeout_s;
  // Before the first command the plant hovers under its hold; that is no engagement.
  if (w.hold != holding_ && held_k_ != kNoCommand) {
    w.change = w.hold ? Watch::Change::kEngaged : Watch::Change::kReleased;
    if (w.hold) ++hold_engagements_;
  }
  if (w.hold && !holding_) hold_altitude_m_ = altitude_m();
  holding_ = w.hold;
  if (w.hold) ++hold_steps_;
  Advance(k, w.hold ? AutopilotHold(hold_altitude_m_) : held_, held_k_, w.hold);
  return w;
}

QuadrotorSample QuadrotorPlantRole::Output(std::int64_t k) const {
  QuadrotorSample q;
  q.k = k;
  q.t_s = StepTime(p_.sim, k);
  q.state = plant_.state();
  // On the deck, rotors stopped: none of the air's disturbances (core/plant.hpp).
  if (!on_deck_) q.truth = plant_.DisturbanceAt(q.t_s);
  q.command_k = command_k_;
  q.autopilot_hold = autopilot_hold_;
  q.on_deck = on_deck_;
  if (touchdown_ && touchdown_->k == k) q.touchdown = touchdown_;
  return q;
}

void QuadrotorPlantRole::Advance(std::int64_t k, const core::QuadrotorInput& input,
                                 std::int64_t command_k, bool autopilot_hold) {
  const int sub = PlantStepsPerControlStep(p_.sim);
  const double dt = p_.sim.plant_dt_s;
  // What the rotors give over each plant step (quadrotor.rotor_lag), else the command itself.
  auto rotors = [&](const core::QuadrotorInput& u) { return lag_ ? lag_->Step(u, dt) : u; };
  if (!gear_ || !deck_) {
    for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(p_.sim, k, j), dt, rotors(input));
  } else {
    // On the deck the motors are off (the vehicle's land detector disarms at contact).
    const core::QuadrotorInput off;
    for (int j = 0; j < sub; ++j) {
      const double t = PlantTime(p_.sim, k, j);
      const core::QuadrotorState before = plant_.state();
      plant_.Step(t, dt, rotors(on_deck_ ? off : input), *gear_, *deck_, !on_deck_);
      if (!on_deck_ && gear_->Clearance(plant_.state(), deck_->At(t + dt)) < 0.0) {
        on_deck_ = true;
        touchdown_ = TouchdownAt(k + 1, t, before);
      }
    }
  }
  command_k_ = command_k;
  autopilot_hold_ = autopilot_hold;
  advanced_k_ = k;
}

// Realtime: state k published, then t_k -> t_k+1 with what the command watch chooses (the
// newest command, taken once as it arrives; the vehicle's own hold once it is stale), the gear
// meeting the newest deck.
bool QuadrotorPlantRole::StepLive(const LiveSamples& in, LiveOut& out) {
  const std::int64_t k = in.k;
  watch_ = Watch{};
  if (in.publish) {
    StepSamples s;
    s.quadrotor = Output(k);
    out.Publish(s);
  }
  if (k >= ControlSteps(p_.sim)) return true;
  if (in.in->vessel && in.of(StepSlot::kVessel).is_new) {
    SeeDeck(*in.in->vessel, StepTime(p_.sim, k));
    out.Used(StepSlot::kVessel);
  }
  if (in.in->command && in.in->command->k != held_k_) {
    Take(in.in->command->k, in.in->command->input, in.of(StepSlot::kCommand).received_s);
    out.Used(StepSlot::kCommand);
  }
  watch_ = AdvanceWatched(k, in.now_s);
  watched_ = true;
  return true;
}

void QuadrotorPlantRole::Report(RoleReport& report) {
  char line[256];
  if (touchdown_ && !told_touchdown_) {
    told_touchdown_ = true;
    const TouchdownSample& t = *touchdown_;
    // For the monitor, which reads ComponentStatus alone.
    report.Figure("touchdown_t_s", t.t_s);
    report.Figure("touchdown_sink_mps", t.sink_speed_mps);
    report.Figure("touchdown_within_limits", t.within_limits() ? 1.0 : 0.0);
    std::snprintf(line, sizeof line, "touchdown at t = %.3f s: sink %.3f m/s, miss %.3f m, %s%s",
                  t.t_s, t.sink_speed_mps, t.miss_distance_m,
                  t.within_limits() ? "within landing.limits" : "outside: ", t.outside.c_str());
    report.Note(NoteLevel::kInfo, line);
  }
  if (watch_.change == Watch::Change::kEngaged) {
    std::snprintf(line, sizeof line,
                  "no fresh command for %.3f s (failsafe.plant_command_timeout_s) at step %lld: "
                  "the autopilot holds",
                  watch_.command_age_s, static_cast<long long>(advanced_k_));
    report.Note(NoteLevel::kWarn, line);
  } else if (watch_.change == Watch::Change::kReleased) {
    std::snprintf(line, sizeof line,
                  "commands are back at step %lld: following ControlCommand %lld",
                  static_cast<long long>(advanced_k_), static_cast<long long>(held_k_));
    report.Note(NoteLevel::kInfo, line);
  }
  watch_.change = Watch::Change::kNone;
}

std::vector<std::pair<std::string, double>> QuadrotorPlantRole::Figures() const {
  if (!watched_) return {};
  return {{"autopilot_hold_engagements", static_cast<double>(hold_engagements_)},
          {"autopilot_hold_steps", static_cast<double>(hold_steps_)}};
}

std::string QuadrotorPlantRole::Fault() const {
  if (finite()) return {};
  char line[160];
  std::snprintf(line, sizeof line,
                "the plant's state is not finite after step %lld (t = %g s): stopping",
                static_cast<long long>(advanced_k_), StepTime(p_.sim, advanced_k_ + 1));
  return line;
}

std::string QuadrotorPlantRole::Describe() const {
  char line[160];
  std::snprintf(line, sizeof line, " (plant step %g s, seed %llu)", p_.sim.plant_dt_s,
                static_cast<unsigned long long>(p_.sim.seed));
  return line;
}

core::QuadrotorInput QuadrotorPlantRole::HoverInput() const {
  return core::ThrustTorqueFromInput(p_.quadrotor, p_.quadrotor_initial.eta_rad,
                                     HoverU(p_.quadrotor));
}

core::QuadrotorInput QuadrotorPlantRole::AutopilotHold(double hold_altitude_m) const {
  // Gains of the stand-in autopilot: attitude 4 /s^2 and 3 /s; altitude 1 /s^2 and 2 /s
  // (critically damped).
  constexpr double kAttitude = 4.0, kRate = 3.0, kAltitude = 1.0, kClimb = 2.0;
  const core::QuadrotorState& x = plant_.state();
  const core::Vec3 v_E = core::BodyToEarth(x.eta_rad) * x.V_B_mps;
  const double n = std::max(std::cos(x.eta_rad[0]) * std::cos(x.eta_rad[1]), 0.3);
  const double g = p_.quadrotor.gravity_mps2;
  core::Vec4 U;
  U[0] = std::clamp(g - kClimb * v_E[2] - kAltitude * (x.p_E_m[2] - hold_altitude_m), 0.0, 2.0 * g);
  U[1] = -kAttitude * x.eta_rad[0] - kRate * x.Omega_B_radps[0];
  U[2] = -kAttitude * x.eta_rad[1] - kRate * x.Omega_B_radps[1];
  U[3] = -kRate * x.Omega_B_radps[2];
  core::QuadrotorInput in = core::ThrustTorqueFromInput(p_.quadrotor, x.eta_rad, U);
  in.F_total_N = p_.quadrotor.mass_kg * U[0] / n;
  return in;
}

bool QuadrotorPlantRole::finite() const {
  const core::QuadrotorState& x = plant_.state();
  return x.p_E_m.allFinite() && x.eta_rad.allFinite() && x.V_B_mps.allFinite() &&
         x.Omega_B_radps.allFinite();
}

}  // namespace shipland::sim
