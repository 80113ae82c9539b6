#include "shipland/sim/landing.hpp"

#include <algorithm>
#include <cmath>

namespace shipland::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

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

LandingGuidance::LandingGuidance(const Scenario& s) : p_(s.landing), descent_(s.landing.descent) {
  Reset();
}

void LandingGuidance::Reset() {
  phase_ = LandingPhase::kHold;
  // The first descent begins at descent_start_s exactly, whichever step first sees it due.
  descent_t0_s_ = p_.descent_start_s;
  next_descent_s_ = p_.descent_start_s;
  climbing_ = false;
  wave_offs_ = descents_ = 0;
}

std::optional<PhaseTransition> LandingGuidance::Update(double t_s, FlightMode mode, bool on_deck,
                                                       double z_e) {
  const LandingPhase from = phase_;
  const char* cause = "";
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
      climb_T_s_ = std::max(kPi * dz / (2.0 * p_.descent.descent_speed_mps),
                            kPi * std::sqrt(dz / (2.0 * p_.descent.max_accel_mps2)));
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

core::DescentPoint LandingGuidance::ReferenceAt(double t_s) const {
  switch (phase_) {
    case LandingPhase::kWaveOff: {
      core::DescentPoint p;
      if (!climbing_ || climb_T_s_ <= 0.0) {
        p.z = p_.descent.hold_height_m;
        return p;
      }
      const double dz = p_.descent.hold_height_m - climb_z0_m_;
      const double w = kPi / climb_T_s_;
      const double s = std::clamp(t_s - climb_t0_s_, 0.0, climb_T_s_);
      p.z = climb_z0_m_ + 0.5 * dz * (1.0 - std::cos(w * s));
      p.z_dot = 0.5 * dz * w * std::sin(w * s);
      p.z_ddot = 0.5 * dz * w * w * std::cos(w * s);
      return p;
    }
    case LandingPhase::kHold:
      return descent_.At(-1.0);  // before the descent: the hold
    default:
      return descent_.At(t_s - descent_t0_s_);
  }
}

}  // namespace shipland::sim
