#include "shipland/sim/roles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "shipland/core/checks.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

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

core::Vec4 HoverU(const Scenario& s) {
  return core::Vec4(s.quadrotor.gravity_mps2, 0.0, 0.0, 0.0);
}

double StepTime(const Scenario& s, std::int64_t k) {
  return static_cast<double>(k) * s.sim.control_dt_s;
}

double PlantTime(const Scenario& s, std::int64_t k, int j) {
  return static_cast<double>(k * s.PlantStepsPerControlStep() + j) * s.sim.plant_dt_s;
}

StepSlot SlotOf(const char* topic) {
  namespace t = topology;
  const auto is = [topic](const char* name) { return std::strcmp(topic, name) == 0; };
  if (is(t::kVesselState) || is(t::kVesselTruth)) return StepSlot::kVessel;
  if (is(t::kQuadrotorState) || is(t::kQuadrotorTruth)) return StepSlot::kQuadrotor;
  if (is(t::kDisturbanceEstimate)) return StepSlot::kEstimate;
  if (is(t::kControlCommand) || is(t::kLandingStatus)) return StepSlot::kCommand;
  return StepSlot::kNone;
}

bool CopySlot(StepSlot slot, const StepSamples& from, StepSamples& to) {
  switch (slot) {
    case StepSlot::kVessel:
      to.vessel = from.vessel;
      return true;
    case StepSlot::kQuadrotor:
      to.quadrotor = from.quadrotor;
      return true;
    case StepSlot::kEstimate:
      to.estimate = from.estimate;
      return true;
    case StepSlot::kCommand:
      to.command = from.command;
      return true;
    case StepSlot::kNone:
      break;
  }
  return false;
}

bool CopyTopic(const char* topic, const StepSamples& from, StepSamples& to) {
  return CopySlot(SlotOf(topic), from, to);
}

// --- vessel_motion ---------------------------------------------------------------------------

VesselMotionRole::VesselMotionRole(const Scenario& s, const VesselStream* stream)
    : s_(Checked(s)), stream_(stream), plant_(s.vessel, s.vessel_disturbance) {
  if (s.waves.on && stream == nullptr) waves_.emplace(s.waves.sea, s.waves.response);
  if (s.sensor.on && stream == nullptr) {
    const core::DeckSensorParams& p = s.sensor.params;
    sensor_ = true;
    sensor_period_ =
        std::max<std::int64_t>(1, std::llround(1.0 / (p.rate_hz * s.sim.control_dt_s)));
    sensor_latency_ = std::llround(p.latency_s / s.sim.control_dt_s);
    heave_noise_rms_m_ = core::HeaveNoiseRms(p, waves_ ? std::sqrt(waves_->HeaveVariance()) : 0.0);
    history_.resize(static_cast<std::size_t>(sensor_period_ + sensor_latency_ + 1));
  }
  Reset();
}

void VesselMotionRole::Reset() {
  plant_.Reset(s_.vessel_initial);
  for (auto& h : history_) h.k = -1;
  last_truth_.k = -1;
  last_k_ = -1;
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
  const VesselSample truth = TrueOutput(k);
  return sensor_ ? Measured(truth) : truth;
}

VesselSample VesselMotionRole::TrueOutput(std::int64_t k) const {
  // Output(k) and Advance(k) both ask for it, with the model at step k: computed once.
  if (last_truth_.k == k) return last_truth_;
  const double t = StepTime(s_, k);
  VesselSample& v = last_truth_;
  v = VesselSample{};
  v.k = k;
  v.t_s = t;
  v.state = plant_.state();
  v.kinematics = plant_.Kinematics();
  v.truth = plant_.DisturbanceAt(t);
  if (waves_) {
    // The waves move the deck in heave, roll and pitch (docs/modelling.md W3); the 4-DOF
    // model keeps surge, sway and yaw. The heave is known exactly: no heave disturbance term.
    const core::DeckMotion d = waves_->At(t);
    v.state.z2_m = s_.vessel_initial.z2_m + d.heave_m;
    v.state.w2_mps = d.heave_rate_mps;
    v.kinematics.z2_m = v.state.z2_m;
    v.kinematics.w2_mps = d.heave_rate_mps;
    v.kinematics.heave_acc_mps2 = d.heave_acc_mps2;
    v.deck = {d.roll_rad, d.pitch_rad, d.roll_rate_radps, d.pitch_rate_radps};
    v.truth.d_tf[2] = 0.0;
  }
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
  last_k_ = k;
  out.vessel = Output(k);
  return out.vessel.has_value();
}

VesselSample VesselMotionRole::Measured(const VesselSample& truth) const {
  // The sensor's newest sample delivered at step k: taken at step m (before the run, step 0).
  const std::int64_t taken = std::max<std::int64_t>(truth.k - sensor_latency_, 0);
  const std::int64_t j = taken / sensor_period_, m = j * sensor_period_;
  const VesselSample* at = &truth;
  if (m != truth.k) {
    const VesselSample& h = history_[static_cast<std::size_t>(m) % history_.size()];
    if (h.k == m) at = &h;  // else (steps advanced without a sample kept): the truth of now
  }
  const core::DeckSensorError e = core::SampleError(s_.sensor.params, heave_noise_rms_m_, j);
  VesselSample v = truth;
  v.state.z2_m = at->state.z2_m + e.z2_m;
  v.state.w2_mps = at->state.w2_mps + e.w2_mps;
  v.kinematics.z2_m = v.state.z2_m;
  v.kinematics.w2_mps = v.state.w2_mps;
  v.kinematics.heave_acc_mps2 = at->kinematics.heave_acc_mps2 + e.heave_acc_mps2;
  v.deck.roll_rad = at->deck.roll_rad + e.roll_rad;
  v.deck.pitch_rad = at->deck.pitch_rad + e.pitch_rad;
  v.deck.roll_rate_radps = at->deck.roll_rate_radps + e.roll_rate_radps;
  v.deck.pitch_rate_radps = at->deck.pitch_rate_radps + e.pitch_rate_radps;
  // Measured less true, at this step.
  v.sensor_error = {v.state.z2_m - truth.state.z2_m,
                    v.state.w2_mps - truth.state.w2_mps,
                    v.kinematics.heave_acc_mps2 - truth.kinematics.heave_acc_mps2,
                    v.deck.roll_rad - truth.deck.roll_rad,
                    v.deck.pitch_rad - truth.deck.pitch_rad,
                    v.deck.roll_rate_radps - truth.deck.roll_rate_radps,
                    v.deck.pitch_rate_radps - truth.deck.pitch_rate_radps};
  return v;
}

VesselSample TrueVessel(const VesselSample& measured) {
  const core::DeckSensorError& e = measured.sensor_error;
  VesselSample v = measured;
  v.state.z2_m -= e.z2_m;
  v.state.w2_mps -= e.w2_mps;
  v.kinematics.z2_m = v.state.z2_m;
  v.kinematics.w2_mps = v.state.w2_mps;
  v.kinematics.heave_acc_mps2 -= e.heave_acc_mps2;
  v.deck.roll_rad -= e.roll_rad;
  v.deck.pitch_rad -= e.pitch_rad;
  v.deck.roll_rate_radps -= e.roll_rate_radps;
  v.deck.pitch_rate_radps -= e.pitch_rate_radps;
  v.sensor_error = {};
  return v;
}

void VesselMotionRole::Advance(std::int64_t k) {
  last_k_ = std::max(last_k_, k + 1);
  if (stream_ != nullptr) return;
  if (sensor_) history_[static_cast<std::size_t>(k) % history_.size()] = TrueOutput(k);
  const int sub = s_.PlantStepsPerControlStep();
  for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(s_, k, j), s_.sim.plant_dt_s);
}

// --- quadrotor_plant -------------------------------------------------------------------------

QuadrotorPlantRole::QuadrotorPlantRole(const Scenario& s)
    : s_(Checked(s)),
      plant_(s.quadrotor, s.quadrotor_disturbance, s.PlantStepsPerNoiseDraw(), s.sim.seed) {
  if (s.gear.on) gear_.emplace(s.gear.params, s.quadrotor, s.sim.plant_dt_s);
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
  if (!gear_) return;
  deck_ = DeckTrackOf(TrueVessel(v));
  if (as_of_s) deck_->t0_s = *as_of_s;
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
  const core::Vec3 point =
      d.origin_E + d.R * core::Vec3(s_.landing.point_x_m, s_.landing.point_y_m, 0.0);
  td.miss_distance_m = std::hypot(x.p_E_m.x() - point.x(), x.p_E_m.y() - point.y());
  td.deck_roll_rad = deck_->roll_rad + deck_->roll_rate_radps * tau;
  td.deck_pitch_rad = deck_->pitch_rad + deck_->pitch_rate_radps * tau;
  td.deck_heave_rate_mps = d.velocity_E.z();
  td.roll_rad = x.eta_rad.x();
  td.pitch_rad = x.eta_rad.y();
  td.outside = OutsideLimits(s_.landing.limits, td);
  return td;
}

namespace {
core::QuadrotorState InitialQuadrotorState(const Scenario& s) {
  core::QuadrotorState x = s.quadrotor_initial;
  // Over a deck in waves, z1(0) is above the deck's heave at t = 0: the sea's random phase
  // would otherwise start the quadrotor inside a deck that happens to be high.
  if (s.waves.on) {
    x.p_E_m.z() +=
        s.vessel_initial.z2_m + core::WaveDeck(s.waves.sea, s.waves.response).At(0.0).heave_m;
  }
  return x;
}
}  // namespace

void QuadrotorPlantRole::Reset() {
  plant_.Reset(InitialQuadrotorState(s_));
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
  const int sub = s_.PlantStepsPerControlStep();
  const double dt = s_.sim.plant_dt_s;
  if (!gear_ || !deck_) {
    for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(s_, k, j), dt, input);
  } else {
    // On the deck the motors are off (the vehicle's land detector disarms at contact).
    const core::QuadrotorInput off;
    for (int j = 0; j < sub; ++j) {
      const double t = PlantTime(s_, k, j);
      const core::QuadrotorState before = plant_.state();
      plant_.Step(t, dt, on_deck_ ? off : input, *gear_, *deck_, !on_deck_);
      if (!on_deck_ && gear_->Clearance(plant_.state(), deck_->At(t + dt)) < 0.0) {
        on_deck_ = true;
        touchdown_ = TouchdownAt(k + 1, t, before);
      }
    }
  }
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
  e.t_s = StepTime(s_, k);
  e.Dhat = observer_.Dhat();
  e.z = observer_.z();
  e.next = observer_.Predict(U0_next, s_.sim.control_dt_s);
  e.next_command_k = next_command_k;
  return e;
}

EstimateSample ObserverRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                  const core::Vec4& U0_prev, double dt_s, const core::Vec4& U0_next,
                                  std::int64_t next_command_k) {
  return Step(q.k, core::ComputeRelative(s_.quadrotor, q.state, v), U0_prev, dt_s, U0_next,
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
  out.estimate =
      Step(*in.quadrotor, in.vessel->kinematics, U0_prev, s_.sim.control_dt_s, last_U0_, next_k);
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
                                                         const core::Vec4& U0_prev,
                                                         const core::Vec4& U0_next,
                                                         std::int64_t next_command_k) {
  if (started_ && q.k <= last_k_) return std::nullopt;
  // The steps' nominal length, as in lockstep (StepTime(k) - StepTime(k - 1) differs from it
  // by rounding), so that a prediction made at the step before is the estimate exactly.
  const double dt = static_cast<double>(q.k - last_k_) * s_.sim.control_dt_s;
  return Step(q, v, U0_prev, dt, U0_next, next_command_k);
}

}  // namespace shipland::sim
