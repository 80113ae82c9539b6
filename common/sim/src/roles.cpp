#include "shipland/sim/roles.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "shipland/core/checks.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

namespace {
// The step settings every role derives its times from (the core checks its own parameters).
const Scenario& Checked(const Scenario& s) {
  core::RequirePositive("sim.horizon_s", s.sim.horizon_s);
  core::RequirePositive("sim.plant_dt_s", s.sim.plant_dt_s);
  core::RequirePositive("sim.control_dt_s", s.sim.control_dt_s);
  core::RequirePositive("sim.noise_dt_s", s.sim.noise_dt_s);
  if (s.PlantStepsPerControlStep() < 1 || s.PlantStepsPerNoiseDraw() < 1 || s.ControlSteps() < 1) {
    throw core::ParameterError(
        "sim: control_dt_s and noise_dt_s must be whole multiples of plant_dt_s, and horizon_s "
        "at least one control step");
  }
  return s;
}
}  // namespace

core::Vec4 HoverU(const Scenario& s) {
  return core::Vec4(s.quadrotor.gravity_mps2, 0.0, 0.0, 0.0);
}

double StepTime(const Scenario& s, std::int64_t k) {
  return static_cast<double>(k) * s.sim.control_dt_s;
}

double PlantTime(const Scenario& s, std::int64_t k, int j) {
  return static_cast<double>(k * s.PlantStepsPerControlStep() + j) * s.sim.plant_dt_s;
}

bool CopyTopic(const char* topic, const StepSamples& from, StepSamples& to) {
  namespace t = topology;
  const auto is = [topic](const char* name) { return std::strcmp(topic, name) == 0; };
  if (is(t::kVesselState) || is(t::kVesselTruth)) {
    to.vessel = from.vessel;
  } else if (is(t::kQuadrotorState) || is(t::kQuadrotorTruth)) {
    to.quadrotor = from.quadrotor;
  } else if (is(t::kDisturbanceEstimate)) {
    to.estimate = from.estimate;
  } else if (is(t::kControlCommand) || is(t::kLandingStatus)) {
    to.command = from.command;
  } else {
    return false;
  }
  return true;
}

// --- vessel_motion ---------------------------------------------------------------------------

VesselMotionRole::VesselMotionRole(const Scenario& s, const VesselStream* stream)
    : s_(Checked(s)), stream_(stream), plant_(s.vessel, s.vessel_disturbance) {
  Reset();
}

void VesselMotionRole::Reset() {
  plant_.Reset(s_.vessel_initial);
}

std::optional<VesselSample> VesselMotionRole::Output(std::int64_t k) const {
  const double t = StepTime(s_, k);
  if (stream_ != nullptr) {
    std::optional<VesselSample> v = stream_->At(t);
    if (v) {
      v->k = k;
      v->t_s = t;
    }
    return v;
  }
  VesselSample v;
  v.k = k;
  v.t_s = t;
  v.state = plant_.state();
  v.kinematics = plant_.Kinematics();
  v.truth = plant_.DisturbanceAt(t);
  return v;
}

std::string Role::NoOutput(std::int64_t k) const {
  return "no output for step " + std::to_string(k);
}

std::string VesselMotionRole::NoOutput(std::int64_t k) const {
  return stream_ != nullptr ? stream_->Gap(StepTime(s_, k)) : Role::NoOutput(k);
}

bool VesselMotionRole::Step(std::int64_t k, const StepSamples&, StepSamples& out) {
  if (k > 0) Advance(k - 1);
  out.vessel = Output(k);
  return out.vessel.has_value();
}

void VesselMotionRole::Advance(std::int64_t k) {
  if (stream_ != nullptr) return;
  const int sub = s_.PlantStepsPerControlStep();
  for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(s_, k, j), s_.sim.plant_dt_s);
}

// --- quadrotor_plant -------------------------------------------------------------------------

QuadrotorPlantRole::QuadrotorPlantRole(const Scenario& s)
    : s_(Checked(s)),
      plant_(s.quadrotor, s.quadrotor_disturbance, s.PlantStepsPerNoiseDraw(), s.sim.seed) {
  Reset();
}

void QuadrotorPlantRole::Reset() {
  plant_.Reset(s_.quadrotor_initial);
  command_k_ = kNoCommand;
  autopilot_hold_ = false;
  held_ = HoverInput();
  held_k_ = kNoCommand;
  held_at_s_ = 0.0;
  holding_ = false;
  hold_altitude_m_ = altitude_m();
  hold_engagements_ = hold_steps_ = 0;
}

bool QuadrotorPlantRole::Step(std::int64_t k, const StepSamples& in, StepSamples& out) {
  if (k > 0) {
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
  w.hold = held_k_ == kNoCommand || w.command_age_s > s_.failsafe.plant_command_timeout_s;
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
  q.t_s = StepTime(s_, k);
  q.state = plant_.state();
  q.truth = plant_.DisturbanceAt(q.t_s);
  q.command_k = command_k_;
  q.autopilot_hold = autopilot_hold_;
  return q;
}

void QuadrotorPlantRole::Advance(std::int64_t k, const core::QuadrotorInput& input,
                                 std::int64_t command_k, bool autopilot_hold) {
  const int sub = s_.PlantStepsPerControlStep();
  for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(s_, k, j), s_.sim.plant_dt_s, input);
  command_k_ = command_k;
  autopilot_hold_ = autopilot_hold;
}

core::QuadrotorInput QuadrotorPlantRole::HoverInput() const {
  return core::ThrustTorqueFromInput(s_.quadrotor, s_.quadrotor_initial.eta_rad, HoverU(s_));
}

core::QuadrotorInput QuadrotorPlantRole::AutopilotHold(double hold_altitude_m) const {
  // Gains of the stand-in autopilot: attitude 4 /s^2 and 3 /s; altitude 1 /s^2 and 2 /s
  // (critically damped).
  constexpr double kAttitude = 4.0, kRate = 3.0, kAltitude = 1.0, kClimb = 2.0;
  const core::QuadrotorState& x = plant_.state();
  const core::Vec3 v_E = core::BodyToEarth(x.eta_rad) * x.V_B_mps;
  const double n = std::max(std::cos(x.eta_rad[0]) * std::cos(x.eta_rad[1]), 0.3);
  const double g = s_.quadrotor.gravity_mps2;
  core::Vec4 U;
  U[0] = std::clamp(g - kClimb * v_E[2] - kAltitude * (x.p_E_m[2] - hold_altitude_m), 0.0, 2.0 * g);
  U[1] = -kAttitude * x.eta_rad[0] - kRate * x.Omega_B_radps[0];
  U[2] = -kAttitude * x.eta_rad[1] - kRate * x.Omega_B_radps[1];
  U[3] = -kRate * x.Omega_B_radps[2];
  core::QuadrotorInput in = core::ThrustTorqueFromInput(s_.quadrotor, x.eta_rad, U);
  in.F_total_N = s_.quadrotor.mass_kg * U[0] / n;
  return in;
}

bool QuadrotorPlantRole::finite() const {
  const core::QuadrotorState& x = plant_.state();
  return x.p_E_m.allFinite() && x.eta_rad.allFinite() && x.V_B_mps.allFinite() &&
         x.Omega_B_radps.allFinite();
}

// --- disturbance_observer --------------------------------------------------------------------

ObserverRole::ObserverRole(const Scenario& s) : s_(Checked(s)), observer_(s.observer) {}

EstimateSample ObserverRole::Step(std::int64_t k, const core::RelativeState& rel,
                                  const core::Vec4& U0_prev, double dt_s) {
  if (!started_) {
    observer_.Reset(rel);
    started_ = true;
  } else {
    observer_.Update(rel, U0_prev, dt_s);  // (13)
  }
  EstimateSample e;
  e.k = k;
  e.t_s = StepTime(s_, k);
  e.Dhat = observer_.Dhat();
  e.z = observer_.z();
  return e;
}

EstimateSample ObserverRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                  const core::Vec4& U0_prev, double dt_s) {
  return Step(q.k, core::ComputeRelative(s_.quadrotor, q.state, v), U0_prev, dt_s);
}

bool ObserverRole::Step(std::int64_t k, const StepSamples& in, StepSamples& out) {
  if (in.command && in.command->finite()) last_U0_ = in.command->control.U0;
  out.estimate = Step(*in.quadrotor, in.vessel->kinematics, k > 0 ? last_U0_ : core::Vec4::Zero(),
                      s_.sim.control_dt_s);
  return true;
}

core::Vec4 ObserverRole::AssumedU0(const QuadrotorSample& q, const core::Vec4* held_U0,
                                   const core::Vec4* newest_U0) const {
  if (q.command_k == kNoCommand || q.autopilot_hold) return HoverU(s_);
  if (held_U0 != nullptr) return *held_U0;
  if (newest_U0 != nullptr) return *newest_U0;  // not seen yet: the newest
  return HoverU(s_);
}

std::optional<EstimateSample> ObserverRole::StepRealtime(const QuadrotorSample& q,
                                                         const core::VesselKinematics& v,
                                                         const core::Vec4& U0_prev) {
  if (started_ && q.t_s - t_prev_s_ <= 0.0) return std::nullopt;
  const double dt = q.t_s - t_prev_s_;
  t_prev_s_ = q.t_s;
  return Step(q, v, U0_prev, dt);
}

// --- landing_controller ----------------------------------------------------------------------

namespace {
core::ControllerParams HoldParams(const Scenario& s) {
  core::RequirePositive("failsafe.hold_gain_per_s", s.failsafe.hold_gain_per_s);
  core::ControllerParams p = s.controller;
  p.k1[0] = s.failsafe.hold_gain_per_s;
  p.k2[0] = std::max(p.k2[0], 2.0 * s.failsafe.hold_gain_per_s);
  return p;
}
}  // namespace

ControllerRole::ControllerRole(const Scenario& s)
    : s_(Checked(s)),
      controller_(s.controller),
      hold_controller_(HoldParams(s)),
      ladder_(s.failsafe, s.sim.control_dt_s),
      deck_(s.failsafe) {}

void ControllerRole::CountTime(double now_s) {
  if (last_step_now_s_ >= 0 && now_s > last_step_now_s_) {
    stats_.time_in_mode_s[static_cast<int>(ladder_.mode())] += now_s - last_step_now_s_;
  }
  if (now_s > last_step_now_s_) last_step_now_s_ = now_s;
}

std::optional<ModeTransition> ControllerRole::Watch(double now_s,
                                                    const FlightModeLadder::Views& views) {
  CountTime(now_s);
  std::optional<ModeTransition> t = ladder_.Update(now_s, views);
  if (t && t->from == FlightMode::kTracking) degraded_since_s_ = now_s;
  Count(t, nullptr);
  return t;
}

void ControllerRole::Reset() {
  ladder_ = FlightModeLadder(s_.failsafe, s_.sim.control_dt_s);
  deck_ = DeckBound(s_.failsafe);
  last_good_Dhat_ = core::Vec4::Zero();
  degraded_since_s_ = 0.0;
  stats_ = Stats{};
  last_step_now_s_ = -1.0;
  last_transition_.reset();
}

bool ControllerRole::Step(std::int64_t k, const StepSamples& in, StepSamples& out) {
  Inputs step;
  step.now_s = StepTime(s_, k);
  step.views = FreshViews(k);
  step.q = &*in.quadrotor;
  step.vessel = &in.vessel->kinematics;
  step.vessel_new = true;
  step.Dhat = &in.estimate->Dhat;
  out.command = Step(step, &last_transition_);
  return true;
}

FlightModeLadder::Views ControllerRole::Judge(const FlightModeLadder::Views& raw) {
  return ladder_.Judge(raw, s_.ControlSteps());
}

bool ControllerRole::AnswersWithoutEstimate(const FlightModeLadder::Views& judged) const {
  return judged.estimate.age_s > ladder_.estimate_health().max_age_s() ||
         ladder_.mode() != FlightMode::kTracking;
}

void ControllerRole::Count(const std::optional<ModeTransition>& t, const QuadrotorSample* q) {
  if (!t) return;
  ++stats_.transitions;
  if (t->diverged && q != nullptr && stats_.diverged_at_step < 0) {
    stats_.diverged_at_step = q->k;
    stats_.diverged_why = t->cause;
  }
}

std::vector<std::pair<std::string, double>> ControllerRole::Figures() const {
  std::vector<std::pair<std::string, double>> f;
  f.emplace_back("mode_transitions", static_cast<double>(stats_.transitions));
  for (int m = 1; m < 4; ++m) {
    f.emplace_back(std::string("time_in_") + ToString(static_cast<FlightMode>(m)) + "_s",
                   stats_.time_in_mode_s[m]);
  }
  if (stats_.commands_not_finite > 0) {
    f.emplace_back("commands_not_finite", static_cast<double>(stats_.commands_not_finite));
  }
  if (stats_.diverged_at_step >= 0) {
    f.emplace_back("diverged_at_step", static_cast<double>(stats_.diverged_at_step));
  }
  return f;
}

bool CommandSample::finite() const {
  return control.U.allFinite() && control.U0.allFinite() && std::isfinite(input.F_total_N) &&
         input.M_B_Nm.allFinite();
}

FlightModeLadder::Views ControllerRole::FreshViews(std::int64_t k) {
  InputView v;
  v.heard = true;
  v.newest_seq = k;
  return FlightModeLadder::Views{v, v, v};
}

CommandSample ControllerRole::Step(const Inputs& in, std::optional<ModeTransition>* transition) {
  CountTime(in.now_s);
  std::optional<ModeTransition> t = ladder_.Update(in.now_s, in.views);
  if (t && t->from == FlightMode::kTracking) degraded_since_s_ = in.now_s;
  if (in.vessel_new && ladder_.vessel_health().healthy()) deck_.Add(in.now_s, *in.vessel);
  auto holding = [](FlightMode m) {
    return m == FlightMode::kHoldClear || m == FlightMode::kAbort;
  };
  auto begin_hold = [&] { hold_floor_m_ = in.q->state.p_E_m[2]; };
  if (t && holding(t->to) && !holding(t->from)) begin_hold();
  auto run = [&](FlightMode mode) {
    core::Vec4 Dhat;
    if (mode == FlightMode::kTracking && in.Dhat != nullptr) {
      Dhat = *in.Dhat;
      last_good_Dhat_ = Dhat;
    } else {
      Dhat = last_good_Dhat_ * EstimateDecay(s_.failsafe, in.now_s - degraded_since_s_);
    }
    if (!holding(mode)) return StepInMode(mode, *in.q, *in.vessel, Dhat);
    // Clear of the deck bound, and never lower than where the hold began.
    const core::VesselKinematics deck = deck_.known() ? deck_.HeldDeck(in.now_s) : *in.vessel;
    const double above =
        mode == FlightMode::kAbort ? s_.failsafe.abort_height_m : s_.failsafe.hold_clearance_m;
    return StepInMode(mode, *in.q, deck, Dhat, std::max(above, hold_floor_m_ - deck.z2_m));
  };
  CommandSample c = run(ladder_.mode());
  if (!c.outside_envelope.empty()) {
    if (auto d = ladder_.Diverged(in.now_s, c.outside_envelope)) {
      if (d->from == FlightMode::kTracking) degraded_since_s_ = in.now_s;
      if (!holding(d->from)) begin_hold();
      t = d;
      const std::string why = c.outside_envelope;
      c = run(FlightMode::kAbort);
      c.outside_envelope = why;
    }
  }
  Count(t, in.q);
  if (!c.finite()) ++stats_.commands_not_finite;
  if (transition != nullptr) *transition = t;
  return c;
}

CommandSample ControllerRole::Step(std::int64_t k, const core::RelativeState& rel,
                                   const core::QuadrotorState& x1, const core::Vec4& Dhat) const {
  CommandSample c;
  c.k = k;
  c.t_s = StepTime(s_, k);
  c.control = controller_.Compute(rel, Dhat, s_.reference);  // (16)-(27), (10)
  c.input = core::ThrustTorqueFromInput(s_.quadrotor, x1.eta_rad, c.control.U);
  c.e1 = rel.e1;
  c.e2 = rel.e2;
  c.within_touchdown_band = std::abs(rel.e1[0]) < kTouchdownBand_m;
  c.outside_envelope = OutsideEnvelope(s_.failsafe.relative, rel);
  return c;
}

CommandSample ControllerRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                   const core::Vec4& Dhat) const {
  return Step(q.k, core::ComputeRelative(s_.quadrotor, q.state, v), q.state, Dhat);
}

CommandSample ControllerRole::StepInMode(FlightMode mode, const QuadrotorSample& q,
                                         const core::VesselKinematics& v, const core::Vec4& Dhat,
                                         std::optional<double> height_m) const {
  if (mode == FlightMode::kTracking || mode == FlightMode::kNoEstimate) {
    CommandSample c = Step(q, v, Dhat);
    c.mode = mode;
    return c;
  }
  const core::RelativeState rel = core::ComputeRelative(s_.quadrotor, q.state, v);
  core::Reference ref;
  ref.e1d[0] = height_m ? *height_m
                        : (mode == FlightMode::kAbort ? s_.failsafe.abort_height_m
                                                      : s_.failsafe.hold_clearance_m);
  CommandSample c;
  c.k = q.k;
  c.t_s = StepTime(s_, q.k);
  c.control = hold_controller_.Compute(rel, Dhat, ref);
  c.input = core::ThrustTorqueFromInput(s_.quadrotor, q.state.eta_rad, c.control.U);
  c.e1 = rel.e1;
  c.e2 = rel.e2;
  c.mode = mode;
  c.outside_envelope = OutsideEnvelope(s_.failsafe.relative, rel);
  return c;
}

core::Vec4 TrueLumpedDisturbance(const Scenario& s, const core::Vec3& eta1_rad,
                                 const core::QuadrotorDisturbanceTerms& quad_truth,
                                 const core::VesselDisturbanceTerms& vessel_truth,
                                 const core::ControlOutput& control, core::Vec4* d_out) {
  const core::Vec4 d =
      core::ModelDisturbance(s.quadrotor, s.vessel, eta1_rad, quad_truth, vessel_truth);  // (8)
  if (d_out != nullptr) *d_out = d;
  return control.U - control.U0 + d;  // (12)
}

}  // namespace shipland::sim
