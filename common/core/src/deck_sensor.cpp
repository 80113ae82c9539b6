#include "shipland/core/deck_sensor.hpp"

#include <algorithm>

#include "shipland/core/disturbances.hpp"

namespace shipland::core {

namespace {
// SplitMix64's finaliser: sample j's seed, far from sample j + 1's.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace

double HeaveNoiseRms(const DeckSensorParams& p, double heave_rms_m) {
  return std::max(p.heave_noise_m, p.heave_noise_fraction * heave_rms_m);
}

DeckSensorError SampleError(const DeckSensorParams& p, double heave_noise_rms_m, std::int64_t j) {
  GaussianNoise g(Mix(p.seed ^ Mix(static_cast<std::uint64_t>(j))));
  DeckSensorError e;
  e.z2_m = p.heave_bias_m + heave_noise_rms_m * g.Next();
  e.w2_mps = p.heave_rate_noise_mps * g.Next();
  e.heave_acc_mps2 = p.heave_acc_noise_mps2 * g.Next();
  e.roll_rad = p.roll_bias_rad + p.attitude_noise_rad * g.Next();
  e.pitch_rad = p.pitch_bias_rad + p.attitude_noise_rad * g.Next();
  e.roll_rate_radps = p.attitude_rate_noise_radps * g.Next();
  e.pitch_rate_radps = p.attitude_rate_noise_radps * g.Next();
  return e;
}

}  // namespace shipland::core
