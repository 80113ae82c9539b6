#include "shipland/sim/landing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shipland/core/checks.hpp"

namespace shipland::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;

// How long a raised cosine z0 + dz (1 - cos(pi s / T)) / 2 takes to stay within speed v and
// acceleration a: its speed peaks at pi dz / (2 T), its acceleration at pi^2 dz / (2 T^2).
double RaisedCosineTime(double dz, double v, double a) {
  dz = std::abs(dz);
  return std::max(kPi * dz / (2.0 * v), kPi * std::sqrt(dz / (2.0 * a)));
}

// That raised cosine s seconds in, resting at z0 + dz from T on.
core::DescentPoint RaisedCosine(double z0, double dz, double T, double s) {
  core::DescentPoint p;
  if (T <= 0.0) {
    p.z = z0 + dz;
    return p;
  }
  const double w = kPi / T;
  const double u = std::clamp(s, 0.0, T);
  p.z = z0 + 0.5 * dz * (1.0 - std::cos(w * u));
  p.z_dot = 0.5 * dz * w * std::sin(w * u);
  p.z_ddot = s < T ? 0.5 * dz * w * w * std::cos(w * u) : 0.0;
  return p;
}
}  // namespace

const char* ToString(LandingPhase p) {
  switch (p) {
    case LandingPhase::kNone:
      return "NONE";
    case LandingPhase::kHold:
      return "HOLD";
    case LandingPhase::kDescend:
      return "DESCEND";
    case LandingPhase::kFinal:
      return "FINAL";
    case LandingPhase::kTouchdown:
      return "TOUCHDOWN";
    case LandingPhase::kWaveOff:
      return "WAVE_OFF";
  }
  return "?";
}

core::DescentParams FinalDescentParams(const LandingSettings& p) {
  const core::DescentParams& d = p.descent;
  const double span = p.final_height_m - d.touchdown_height_m;
  const double vt = d.touchdown_speed_mps, a = d.max_accel_mps2;
  // Reaching v from rest and slowing to vt takes pi (2 v^2 - vt^2) / (4 a) of height.
  const double least = kPi * vt * vt / (4.0 * a);
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.4g", v);
    return std::string(b);
  };
  if (!(p.final_height_m < d.hold_height_m)) {
    throw core::ParameterError("landing.final_height_m: " + num(p.final_height_m) +
                               " is not allowed: with landing.window it must be below "
                               "hold_height_m (" +
                               num(d.hold_height_m) + ")");
  }
  if (!(span >= least)) {
    throw core::ParameterError(
        "landing.final_height_m: " + num(p.final_height_m) +
        " is not allowed: with landing.window the final descent starts at rest there and "
        "reaches touchdown_speed_mps at max_accel_mps2, so it must be at least " +
        num(d.touchdown_height_m + least) + " m");
  }
  core::DescentParams f = d;
  f.hold_height_m = p.final_height_m;
  const double fastest = std::sqrt((4.0 * a * span / kPi + vt * vt) / 2.0);
  f.descent_speed_mps = std::max(vt, std::min(d.descent_speed_mps, 0.999 * fastest));
  return f;
}

LandingGuidance::LandingGuidance(const Scenario& s)
    : LandingGuidance(ControllerRoleParams::Of(s)) {}

LandingGuidance::LandingGuidance(const ControllerRoleParams& s)
    : p_(s.landing), descent_(s.landing.descent) {
  if (p_.window.on) {
    final_.emplace(FinalDescentParams(p_));
    // To the final height along a raised cosine within the descent's speed and acceleration.
    approach_s_ = RaisedCosineTime(p_.descent.hold_height_m - p_.final_height_m,
                                   p_.descent.descent_speed_mps, p_.descent.max_accel_mps2);
    window_.emplace(s.landing, s.sim.horizon_s, s.sensor_latency_s, final_->TouchdownTime());
    // The recorded forecast's horizon: the touchdown time to a whole step, so that the run has
    // a step at the time each forecast is for.
    const double dt = s.sim.control_dt_s;
    record_horizon_s_ = std::round(final_->TouchdownTime() / dt) * dt;
  }
  Reset();
}

void LandingGuidance::AddDeck(double t_s, const core::VesselKinematics& v,
                              const core::DeckAttitude& deck) {
  if (window_) window_->Add(t_s, v, deck);
}

DeckForecast LandingGuidance::TouchdownForecast(double now_s) const {
  if (!window_) return {};
  return window_->At(now_s + record_horizon_s_, now_s);
}

std::optional<PhaseTransition> LandingGuidance::WindowUpdate(double t_s) {
  const LandingPhase from = phase_;
  InlineText cause;
  if (phase_ == LandingPhase::kDescend && t_s >= descent_t0_s_ + approach_s_) {
    const double touchdown_s = t_s + final_->TouchdownTime();
    if (!window_->Exceeded(touchdown_s, p_.window.margin, p_.window.sigmas)) {
      phase_ = LandingPhase::kFinal;
      final_t0_s_ = t_s;
      cause = "landing.window: the forecast deck is within the limits at touchdown";
    }
  } else if (phase_ == LandingPhase::kFinal) {
    const double touchdown_s = final_t0_s_ + final_->TouchdownTime();
    if (touchdown_s - t_s > p_.window.commit_s) {
      if (const auto e = window_->Exceeded(touchdown_s, 1.0)) {
        phase_ = LandingPhase::kWaveOff;
        climbing_ = false;
        ++wave_offs_;
        cause = "landing.window: ";
        cause += DeckWindow::Describe(*e, t_s).view();
      }
    }
  }
  if (phase_ == from) return std::nullopt;
  return PhaseTransition{t_s, from, phase_, cause};
}

void LandingGuidance::Reset() {
  phase_ = LandingPhase::kHold;
  // The first descent begins at descent_start_s exactly, whichever step first sees it due.
  descent_t0_s_ = p_.descent_start_s;
  next_descent_s_ = p_.descent_start_s;
  climbing_ = false;
  wave_offs_ = descents_ = 0;
  final_t0_s_ = 0.0;
  if (window_) window_->Reset();
}

std::optional<PhaseTransition> LandingGuidance::Update(double t_s, FlightMode mode, bool on_deck,
                                                       double z_e) {
  const LandingPhase from = phase_;
  InlineText cause;
  const bool tracking = mode == FlightMode::kTracking;
  if (phase_ != LandingPhase::kTouchdown && on_deck) {
    phase_ = LandingPhase::kTouchdown;
    cause = "the gear is on the deck";
  } else if (phase_ == LandingPhase::kHold) {
    if (tracking && t_s >= next_descent_s_) {
      phase_ = LandingPhase::kDescend;
      if (descents_ > 0) descent_t0_s_ = t_s;
      ++descents_;
      cause = descents_ == 1 ? "landing.descent_start_s" : "landing.retry_after_s";
    }
  } else if (phase_ == LandingPhase::kDescend || phase_ == LandingPhase::kFinal) {
    if (!tracking) {
      phase_ = LandingPhase::kWaveOff;
      climbing_ = false;
      ++wave_offs_;
      cause = ToString(mode);
    } else if (window_) {
      if (auto w = WindowUpdate(t_s)) cause = w->cause;
    } else if (phase_ == LandingPhase::kDescend &&
               descent_.At(t_s - descent_t0_s_).z < p_.final_height_m) {
      phase_ = LandingPhase::kFinal;
      cause = "landing.final_height_m";
    }
  }
  if (phase_ == LandingPhase::kWaveOff) {
    if (!climbing_ && tracking) {
      // Back to the hold along a raised cosine, no faster than the descent and within its
      // acceleration bound: speed pi dz / (2 T), acceleration pi^2 dz / (2 T^2).
      const double dz = std::max(0.0, p_.descent.hold_height_m - z_e);
      climbing_ = true;
      climb_t0_s_ = t_s;
      climb_z0_m_ = z_e;
      climb_T_s_ = RaisedCosineTime(dz, p_.descent.descent_speed_mps, p_.descent.max_accel_mps2);
    }
    if (climbing_ && t_s >= climb_t0_s_ + climb_T_s_) {
      phase_ = LandingPhase::kHold;
      next_descent_s_ = t_s + p_.retry_after_s;
      cause = "back at landing.hold_height_m";
    }
  }
  if (phase_ == from) return std::nullopt;
  return PhaseTransition{t_s, from, phase_, cause};
}

core::DescentPoint LandingGuidance::Approach(double tau_s) const {
  // From the hold down to final_height_m, then resting there.
  return RaisedCosine(p_.descent.hold_height_m, p_.final_height_m - p_.descent.hold_height_m,
                      approach_s_, tau_s);
}

core::DescentPoint LandingGuidance::ReferenceAt(double t_s) const {
  switch (phase_) {
    case LandingPhase::kWaveOff:
      if (!climbing_) return RaisedCosine(p_.descent.hold_height_m, 0.0, 0.0, 0.0);
      return RaisedCosine(climb_z0_m_, p_.descent.hold_height_m - climb_z0_m_, climb_T_s_,
                          t_s - climb_t0_s_);
    case LandingPhase::kHold:
      return descent_.At(-1.0);  // before the descent: the hold
    case LandingPhase::kDescend:
      if (!window_) return descent_.At(t_s - descent_t0_s_);
      return Approach(t_s - descent_t0_s_);
    case LandingPhase::kFinal:
    case LandingPhase::kTouchdown:
      if (!window_) return descent_.At(t_s - descent_t0_s_);
      return final_->At(t_s - final_t0_s_);
    default:
      return descent_.At(t_s - descent_t0_s_);
  }
}

}  // namespace shipland::sim
