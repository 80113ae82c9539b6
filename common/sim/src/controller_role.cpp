// landing_controller: the controller role (sim/roles.hpp), the law inside the failsafe ladder.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "shipland/core/checks.hpp"
#include "shipland/sim/controller_role.hpp"

namespace shipland::sim {

// --- landing_controller ----------------------------------------------------------------------

namespace {
core::ControllerParams HoldParams(const ControllerRoleParams& s) {
  core::RequirePositive("failsafe.hold_gain_per_s", s.failsafe.hold_gain_per_s);
  core::ControllerParams p = s.controller;
  p.k1[0] = s.failsafe.hold_gain_per_s;
  p.k2[0] = std::max(p.k2[0], 2.0 * s.failsafe.hold_gain_per_s);
  return p;
}
}  // namespace

ControllerRole::ControllerRole(const Scenario& s) : ControllerRole(ControllerRoleParams::Of(s)) {}

ControllerRole::ControllerRole(ControllerRoleParams params)
    : p_(std::move(params)),
      air_deck_(p_.estimator),
      controller_(p_.controller),
      hold_controller_(HoldParams(p_)),
      ladder_(p_.failsafe, p_.sim.control_dt_s),
      deck_(p_.failsafe) {
  if (p_.landing.on) guidance_.emplace(p_);
  if (p_.landing.on && p_.landing.horizontal.on) {
    over_deck_.emplace(p_.landing, p_.quadrotor);
  }
}

core::Reference ControllerRole::ReferenceAt(double t_s) const {
  core::Reference ref = p_.reference;
  if (guidance_) {
    const core::DescentPoint p = guidance_->ReferenceAt(t_s);
    ref.e1d[0] = p.z;
    ref.e1d_dot[0] = p.z_dot;
    ref.e1d_ddot[0] = p.z_ddot;
  }
  if (over_deck_) {
    ref.e1d[1] = over_deck_->roll();
    ref.e1d[2] = over_deck_->pitch();
    ref.e1d_dot[1] = over_deck_->roll_rate();
    ref.e1d_dot[2] = over_deck_->pitch_rate();
    ref.e1d_ddot[1] = over_deck_->roll_acc();
    ref.e1d_ddot[2] = over_deck_->pitch_acc();
  }
  return ref;
}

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
  air_deck_.Reset();
  ladder_ = FlightModeLadder(p_.failsafe, p_.sim.control_dt_s);
  deck_ = DeckBound(p_.failsafe);
  last_good_Dhat_ = core::Vec4::Zero();
  degraded_since_s_ = 0.0;
  stats_ = Stats{};
  last_step_now_s_ = -1.0;
  last_transition_.reset();
  last_phase_transition_.reset();
  if (guidance_) guidance_->Reset();
  if (over_deck_) over_deck_->Reset();
  next_status_t_s_ = 0.0;
  last_status_.reset();
  last_vessel_k_ = -1;
  told_transition_ = told_phase_ = true;
  told_not_finite_ = false;
}

bool ControllerRole::StatusDue(const CommandSample& out) {
  if (p_.status_rate_hz <= 0.0) return true;
  const std::pair<FlightMode, LandingPhase> said{out.mode, out.phase};
  // Half a control period's tolerance: a period that is a whole number of steps falls on a
  // step whatever the rounding of t_s.
  const double slack_s = 0.5 * p_.sim.control_dt_s;
  const bool due = !last_status_ || *last_status_ != said ||
                   out.t_s + slack_s >= next_status_t_s_ || out.k >= ControlSteps(p_.sim);
  if (!due) return false;
  const double period_s = 1.0 / p_.status_rate_hz;
  next_status_t_s_ = (std::floor((out.t_s + slack_s) / period_s) + 1.0) * period_s;
  last_status_ = said;
  return true;
}

bool ControllerRole::Step(std::int64_t k, const StepSamples& in, StepSamples& out) {
  const VesselSample& v = air_deck_.At(*in.vessel, in.quadrotor->k);
  Inputs step;
  step.now_s = StepTime(p_.sim, k);
  step.views = FreshViews(k);
  step.q = &*in.quadrotor;
  step.vessel = &v.kinematics;
  step.vessel_new = true;
  step.estimate = in.estimate ? &*in.estimate : nullptr;  // of step k - 1; none at step 0
  step.vessel_state = &v.state;
  step.deck = &v.deck;
  out.command = Step(step, &last_transition_);
  out.status_due = out.command->finite() && StatusDue(*out.command);
  Stepped(&*in.quadrotor);
  return true;
}

// Realtime: the newest state once (the trigger), with the newest valid vessel state and the
// estimate of the step before (else the newest), the ladder judging the inputs' views; with no
// new state, the ladder alone. A command that is not finite is not published (it is counted).
bool ControllerRole::StepLive(const LiveSamples& in, LiveOut& out) {
  const FlightModeLadder::Views views =
      Judge({in.of(StepSlot::kQuadrotor).view, in.of(StepSlot::kVessel).view,
             in.of(StepSlot::kEstimate).view});
  if (in.k < 0 || !in.in->quadrotor || !in.in->vessel) {
    last_transition_ = Watch(in.now_s, views);
    Stepped(nullptr);
    return true;
  }
  const QuadrotorSample& q = *in.in->quadrotor;
  const VesselSample& v = air_deck_.At(*in.in->vessel, q.k);
  const Inputs step{in.now_s,
                    views,
                    &q,
                    &v.kinematics,
                    v.k != last_vessel_k_,
                    in.in->estimate ? &*in.in->estimate : nullptr,
                    &v.state,
                    &v.deck};
  last_vessel_k_ = v.k;
  StepSamples s;
  s.command = Step(step, &last_transition_);
  s.status_due = s.command->finite() && StatusDue(*s.command);
  Stepped(&q);
  out.Used(StepSlot::kQuadrotor);
  out.Used(StepSlot::kVessel);
  if (in.in->estimate) out.Used(StepSlot::kEstimate);
  out.Publish(s);
  return true;
}

void ControllerRole::Stepped(const QuadrotorSample* q) {
  told_transition_ = !last_transition_.has_value();
  told_phase_ = q == nullptr || !last_phase_transition_.has_value();
  told_k_ = q != nullptr ? q->k : -1;
  told_t_s_ = q != nullptr ? q->t_s : 0.0;
}

void ControllerRole::Report(RoleReport& report) {
  char line[400];
  if (!told_transition_ && last_transition_) {
    told_transition_ = true;
    const ModeTransition& t = *last_transition_;
    const long long k = told_k_;
    if (t.diverged && k >= 0) {
      std::snprintf(line, sizeof line,
                    "the loop diverged at step %lld (t = %.3f s): %s; flying ABORT", k, told_t_s_,
                    t.cause.c_str());
      report.Note(NoteLevel::kError, line);
    }
    if (k >= 0) {
      std::snprintf(
          line, sizeof line, "%s -> %s at step %lld (t = %.3f s, %.3f s into the loop): %s",
          ToString(t.from), ToString(t.to), k, told_t_s_, report.loop_s(), t.cause.c_str());
    } else {
      std::snprintf(line, sizeof line, "%s -> %s with no new QuadrotorState: %s", ToString(t.from),
                    ToString(t.to), t.cause.c_str());
    }
    report.Note(t.to > t.from ? NoteLevel::kWarn : NoteLevel::kInfo, line);
  }
  if (!told_phase_ && last_phase_transition_) {
    told_phase_ = true;
    const PhaseTransition& t = *last_phase_transition_;
    std::snprintf(line, sizeof line, "landing %s -> %s at t = %.3f s: %s", ToString(t.from),
                  ToString(t.to), t.t_s, t.cause.c_str());
    report.Note(NoteLevel::kInfo, line);
    report.Figure("landing_phase", static_cast<double>(t.to));
    report.Figure("wave_offs", static_cast<double>(stats_.wave_offs));
  }
  if (stats_.commands_not_finite > 0 && !told_not_finite_) {
    told_not_finite_ = true;
    std::snprintf(line, sizeof line, "step %lld: the law gave a non-finite command: not sent",
                  static_cast<long long>(told_k_));
    report.Note(NoteLevel::kError, line);
  }
}

std::string ControllerRole::Failure() const {
  if (stats_.diverged_at_step < 0) return {};
  return "the loop diverged at step " + std::to_string(stats_.diverged_at_step) + ": " +
         stats_.diverged_why;
}

core::Vec4 ControllerRole::EstimateFor(const QuadrotorSample& q, const core::VesselKinematics& v,
                                       const EstimateSample* e) const {
  if (e == nullptr) return core::Vec4::Zero();
  if (e->k != q.k - 1) return e->Dhat;
  return e->next.Complete(core::ComputeRelative(p_.quadrotor, q.state, v).e2);
}

FlightModeLadder::Views ControllerRole::Judge(const FlightModeLadder::Views& raw) {
  return ladder_.Judge(raw, ControlSteps(p_.sim));
}

void ControllerRole::Count(const std::optional<ModeTransition>& t, const QuadrotorSample* q) {
  if (!t) return;
  ++stats_.transitions;
  if (t->diverged && q != nullptr && stats_.diverged_at_step < 0) {
    stats_.diverged_at_step = q->k;
    stats_.diverged_why = t->cause.str();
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
  if (guidance_) {
    f.emplace_back("descents", static_cast<double>(stats_.descents));
    f.emplace_back("wave_offs", static_cast<double>(stats_.wave_offs));
    f.emplace_back("landing_phase", static_cast<double>(guidance_->phase()));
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
  // The landing's phase from the mode the ladder is now in (a failsafe wins over any phase).
  last_phase_transition_.reset();
  if (guidance_) {
    const double t_s = StepTime(p_.sim, in.q->k);
    if (in.vessel_new && ladder_.vessel_health().healthy() && in.deck != nullptr) {
      guidance_->AddDeck(t_s, *in.vessel, *in.deck);
    }
    last_phase_transition_ = guidance_->Update(t_s, ladder_.mode(), in.q->on_deck,
                                               in.q->state.p_E_m[2] - in.vessel->z2_m);
    stats_.descents = guidance_->descents();
    stats_.wave_offs = guidance_->wave_offs();
  }
  if (over_deck_ && in.vessel_state != nullptr) {
    over_deck_->Update(StepTime(p_.sim, in.q->k), in.q->state, *in.vessel_state, in.q->on_deck);
  }
  auto holding = [](FlightMode m) {
    return m == FlightMode::kHoldClear || m == FlightMode::kAbort;
  };
  auto begin_hold = [&] { hold_floor_m_ = in.q->state.p_E_m[2]; };
  if (t && holding(t->to) && !holding(t->from)) begin_hold();
  auto run = [&](FlightMode mode) {
    core::Vec4 Dhat;
    const bool estimated = mode == FlightMode::kTracking && in.estimate != nullptr;
    if (estimated) {
      Dhat = EstimateFor(*in.q, *in.vessel, in.estimate);
      last_good_Dhat_ = Dhat;
    } else {
      Dhat = last_good_Dhat_ * EstimateDecay(p_.failsafe, in.now_s - degraded_since_s_);
    }
    auto used = [&](CommandSample c) {
      c.Dhat = Dhat;
      c.estimate_k = estimated ? in.estimate->k : kNoCommand;
      return c;
    };
    if (!holding(mode)) return used(StepInMode(mode, *in.q, *in.vessel, Dhat));
    // Clear of the deck bound, and never lower than where the hold began.
    const core::VesselKinematics deck = deck_.known() ? deck_.HeldDeck(in.now_s) : *in.vessel;
    const double above =
        mode == FlightMode::kAbort ? p_.failsafe.abort_height_m : p_.failsafe.hold_clearance_m;
    return used(StepInMode(mode, *in.q, deck, Dhat, std::max(above, hold_floor_m_ - deck.z2_m)));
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
  if (guidance_) {
    c.phase = guidance_->phase();
    c.forecast = guidance_->TouchdownForecast(StepTime(p_.sim, in.q->k));
  }
  c.deck_estimate = air_deck_.last();
  if (!c.finite()) ++stats_.commands_not_finite;
  if (over_deck_ && c.finite()) {
    over_deck_->Applied(c.input.F_total_N);
    c.horizontal_dhat = {over_deck_->disturbance_x(), over_deck_->disturbance_y()};
  }
  if (transition != nullptr) *transition = t;
  return c;
}

CommandSample ControllerRole::Step(std::int64_t k, const core::RelativeState& rel,
                                   const core::QuadrotorState& x1, const core::Vec4& Dhat) const {
  CommandSample c;
  c.k = k;
  c.t_s = StepTime(p_.sim, k);
  c.control = controller_.Compute(rel, Dhat, ReferenceAt(c.t_s));  // (16)-(27), (10)
  c.input = core::ThrustTorqueFromInput(p_.quadrotor, x1.eta_rad, c.control.U);
  c.e1 = rel.e1;
  c.e2 = rel.e2;
  c.within_touchdown_band = std::abs(rel.e1[0]) < kTouchdownBand_m;
  c.outside_envelope = OutsideEnvelope(p_.failsafe.relative, rel);
  return c;
}

CommandSample ControllerRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                   const core::Vec4& Dhat) const {
  return Step(q.k, core::ComputeRelative(p_.quadrotor, q.state, v), q.state, Dhat);
}

CommandSample ControllerRole::StepInMode(FlightMode mode, const QuadrotorSample& q,
                                         const core::VesselKinematics& v, const core::Vec4& Dhat,
                                         std::optional<double> height_m) const {
  if (mode == FlightMode::kTracking || mode == FlightMode::kNoEstimate) {
    CommandSample c = Step(q, v, Dhat);
    c.mode = mode;
    return c;
  }
  const core::RelativeState rel = core::ComputeRelative(p_.quadrotor, q.state, v);
  core::Reference ref;
  ref.e1d[0] = height_m ? *height_m
                        : (mode == FlightMode::kAbort ? p_.failsafe.abort_height_m
                                                      : p_.failsafe.hold_clearance_m);
  CommandSample c;
  c.k = q.k;
  c.t_s = StepTime(p_.sim, q.k);
  c.control = hold_controller_.Compute(rel, Dhat, ref);
  c.input = core::ThrustTorqueFromInput(p_.quadrotor, q.state.eta_rad, c.control.U);
  c.e1 = rel.e1;
  c.e2 = rel.e2;
  c.mode = mode;
  c.outside_envelope = OutsideEnvelope(p_.failsafe.relative, rel);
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

std::array<double, 2> TrueHorizontalDisturbance(const Scenario& s, const core::Vec3& eta1_rad,
                                                const core::QuadrotorDisturbanceTerms& quad_truth) {
  const core::Vec3 a = core::BodyToEarth(eta1_rad) * quad_truth.d_f_N / s.quadrotor.mass_kg;
  return {a.x(), a.y()};
}

}  // namespace shipland::sim
