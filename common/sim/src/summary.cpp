#include "shipland/sim/summary.hpp"

#include <cmath>

namespace shipland::sim {

void SummaryAccumulator::AddForecast(const StepRecord& r) {
  // A forecast's time is a later step's within round-off; one that falls between steps (it
  // cannot here: horizons are whole steps) is dropped.
  while (!forecasts_.empty() && forecasts_.front().t_s <= r.t_s + 1e-7) {
    const Pending p = forecasts_.front();
    forecasts_.pop_front();
    if (std::abs(p.t_s - r.t_s) > 1e-7) continue;
    Summary::ForecastError& e = fc_sum_sq_;
    ++e.count;
    e.heave_rms_m += std::pow(p.f.heave_m - r.vessel.z2_m, 2);
    e.heave_rate_rms_mps += std::pow(p.f.heave_rate_mps - r.vessel.w2_mps, 2);
    e.roll_rms_rad += std::pow(p.f.roll_rad - r.deck.roll_rad, 2);
    e.pitch_rms_rad += std::pow(p.f.pitch_rad - r.deck.pitch_rad, 2);
  }
  if (r.forecast.valid) {
    forecasts_.push_back({r.t_s + r.forecast.horizon_s, r.forecast});
    fc_sum_sq_.horizon_s = r.forecast.horizon_s;
  }
}

void SummaryAccumulator::AddEstimate(const StepRecord& r) {
  if (!r.deck_estimate) return;
  const core::DeckValues truth = {
      r.vessel_kinematics.z2_m, r.vessel_kinematics.w2_mps, r.vessel_kinematics.heave_acc_mps2,
      r.deck.roll_rad,          r.deck.pitch_rad,           r.deck.roll_rate_radps,
      r.deck.pitch_rate_radps};
  const core::DeckSensorError& s = r.sensor_error;
  const core::DeckValues received_error = {
      s.z2_m,      s.w2_mps,          s.heave_acc_mps2,  s.roll_rad,
      s.pitch_rad, s.roll_rate_radps, s.pitch_rate_radps};
  ++est_sum_.count;
  for (int i = 0; i < 7; ++i) {
    const double e = r.deck_estimate->value[i] - truth[i];
    const double sd = r.deck_estimate->sd[i];
    est_sum_.rms[i] += e * e;
    est_sum_.received_rms[i] += received_error[i] * received_error[i];
    est_sum_.nees[i] += sd > 0.0 ? e * e / (sd * sd) : 0.0;
  }
}

void SummaryAccumulator::Add(const StepRecord& r) {
  AddForecast(r);
  AddEstimate(r);
  const core::Vec4& e1 = r.rel.e1;
  s_.e1_final = e1;
  s_.e1_max_abs = s_.e1_max_abs.cwiseMax(e1.cwiseAbs());
  // A small tolerance keeps the window from losing its first sample to round-off in t.
  if (r.t_s >= options_.horizon_s - options_.rms_window_s - 1e-9) {
    sum_sq_ += e1.cwiseAbs2();
    ++window_count_;
  }
  const bool inside = std::abs(e1[0]) < options_.settle_band_m;
  if (inside && !inside_band_) entered_band_s_ = r.t_s;
  inside_band_ = inside;
  if (r.phase != last_phase_) {
    if (r.phase == LandingPhase::kDescend) ++s_.descents;
    if (r.phase == LandingPhase::kWaveOff) ++s_.wave_offs;
    last_phase_ = r.phase;
  }
  if (r.control.saturated_mask != 0) ++saturated_steps_;
  for (int i = 0; i < 4; ++i) {
    if (r.control.saturated_mask & (1u << i)) ++saturated_per_input_[i];
  }
  if (r.t_s >= options_.observer_transient_s - 1e-9) {
    s_.observer_error_max_after_transient =
        s_.observer_error_max_after_transient.cwiseMax((r.D - r.Dhat).cwiseAbs());
    if (!r.on_deck) {
      const double truth[6] = {r.D[0],           r.D[1], r.D[2], r.D[3], r.horizontal_D[0],
                               r.horizontal_D[1]};
      const double est[6] = {
          r.Dhat[0], r.Dhat[1], r.Dhat[2], r.Dhat[3], r.horizontal_Dhat[0], r.horizontal_Dhat[1]};
      ++dist_sum_.count;
      for (int i = 0; i < 6; ++i) {
        dist_sum_.rms[i] += (est[i] - truth[i]) * (est[i] - truth[i]);
        dist_sum_.true_rms[i] += truth[i] * truth[i];
      }
    }
  }
  if (!r.quadrotor.Pack().allFinite() || !r.vessel.Pack().allFinite() ||
      !r.control.U0.allFinite() || !r.control.U.allFinite() || !r.Dhat.allFinite() ||
      !e1.allFinite() || !r.rel.e2.allFinite()) {
    if (s_.finite) {
      s_.first_non_finite_step = r.k;
      s_.first_non_finite_t_s = r.t_s;
    }
    s_.finite = false;
  }
  ++s_.steps;
}

Summary SummaryAccumulator::Result() const {
  Summary out = s_;
  if (window_count_ > 0) {
    out.e1_rms_window = (sum_sq_ / static_cast<double>(window_count_)).cwiseSqrt();
  }
  if (inside_band_) out.z_settle_time_s = entered_band_s_;
  if (fc_sum_sq_.count > 0) {
    Summary::ForecastError e = fc_sum_sq_;
    const double n = static_cast<double>(e.count);
    for (double* v : {&e.heave_rms_m, &e.heave_rate_rms_mps, &e.roll_rms_rad, &e.pitch_rms_rad}) {
      *v = std::sqrt(*v / n);
    }
    out.forecast_error = e;
  }
  if (est_sum_.count > 0) {
    Summary::EstimateError e = est_sum_;
    const double n = static_cast<double>(e.count);
    for (int i = 0; i < 7; ++i) {
      e.rms[i] = std::sqrt(e.rms[i] / n);
      e.received_rms[i] = std::sqrt(e.received_rms[i] / n);
      e.nees[i] /= n;
    }
    out.estimate_error = e;
  }
  out.disturbance_error = dist_sum_;
  if (dist_sum_.count > 0) {
    const double n = static_cast<double>(dist_sum_.count);
    for (int i = 0; i < 6; ++i) {
      out.disturbance_error.rms[i] = std::sqrt(dist_sum_.rms[i] / n);
      out.disturbance_error.true_rms[i] = std::sqrt(dist_sum_.true_rms[i] / n);
    }
  }
  if (s_.steps > 0) {
    const double n = static_cast<double>(s_.steps);
    out.saturated_fraction = static_cast<double>(saturated_steps_) / n;
    for (int i = 0; i < 4; ++i) {
      out.saturated_fraction_per_input[i] = static_cast<double>(saturated_per_input_[i]) / n;
    }
  }
  return out;
}

}  // namespace shipland::sim
