// The deck as a ship measures it (docs/modelling.md W5): a marine motion reference unit that
// samples heave, heave rate and acceleration, roll, pitch and their rates at rate_hz, each with
// white noise and a constant bias, delivered latency_s later. Each sample's noise comes from a
// generator seeded with (seed, sample index): the same in any process, whatever else it drew.
#pragma once

#include <cstdint>

#include "shipland/core/vessel.hpp"

namespace shipland::core {

struct DeckSensorParams {
  double rate_hz = 50.0;
  double latency_s = 0.05;
  double heave_noise_m = 0.05;         // RMS: at least this ...
  double heave_noise_fraction = 0.05;  // ... or this share of the deck's heave RMS if larger
  double heave_rate_noise_mps = 0.02;
  double heave_acc_noise_mps2 = 0.05;
  double attitude_noise_rad = 0.05 * 3.14159265358979323846 / 180.0;
  double attitude_rate_noise_radps = 0.1 * 3.14159265358979323846 / 180.0;
  double heave_bias_m = 0.0, roll_bias_rad = 0.0, pitch_bias_rad = 0.0;
  std::uint64_t seed = 1;
};

// The RMS heave noise for a deck of heave RMS heave_rms_m: the larger of the two rules.
double HeaveNoiseRms(const DeckSensorParams& p, double heave_rms_m);

// What sample j of the sensor adds to the true deck: noise of the given heave RMS and the
// other RMS values of p, plus the biases.
DeckSensorError SampleError(const DeckSensorParams& p, double heave_noise_rms_m, std::int64_t j);

}  // namespace shipland::core
