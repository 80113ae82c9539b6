// A vessel in waves (docs/modelling.md W1-W4): a seeded, long-crested JONSWAP sea as a sum of
// regular components, met by a ship at a forward speed (encounter frequency), and the deck's
// heave, roll and pitch through a second-order response operator per axis. The motion is a
// closed form in t: the same seed gives the same deck at the same instant in any process.
#pragma once

#include <cstdint>
#include <vector>

#include "shipland/core/types.hpp"

namespace shipland::core {

// JONSWAP, shared/LANDING.md: S(w) = alpha g^2 w^-5 exp(-1.25 (wp/w)^4) gamma^r,
// r = exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma 0.07 below wp, 0.09 above; alpha from Hs.
struct SeaParams {
  double Hs_m = 2.5;            // significant wave height, 4 sqrt(m0)
  double Tp_s = 9.0;            // peak period, wp = 2 pi / Tp
  double gamma = 3.3;           // peak enhancement (1: Pierson-Moskowitz)
  double heading_rad = 2.618;   // where the waves come from, relative to the bow: pi head seas,
                                // pi/2 from starboard, 0 following seas
  double ship_speed_mps = 0.0;  // forward speed for the encounter frequency
  int components = 200;         // regular waves in the sum
  double w_min_over_wp = 0.5;   // the band of the sum, in multiples of wp
  double w_max_over_wp = 3.5;
  std::uint64_t seed = 1;
  double g_mps2 = 9.81;
};

// A single-degree-of-freedom response operator H(we) = gain / (1 - r^2 + 2 i zeta r), r = we/wn.
struct ResponseOperator {
  double wn_radps = 1.0;
  double zeta = 0.2;
  double gain = 1.0;
};

struct ShipResponse {
  ResponseOperator heave{0.8, 0.3, 1.0};   // of the wave elevation, m per m
  ResponseOperator roll{0.5, 0.12, 0.6};   // of the wave slope across the ship, rad per rad
  ResponseOperator pitch{0.9, 0.35, 0.5};  // of the wave slope along it, rad per rad
};

// The deck at one instant (the landing point's vertical motion and the deck's attitude).
struct DeckMotion {
  double heave_m = 0.0, heave_rate_mps = 0.0, heave_acc_mps2 = 0.0;
  double roll_rad = 0.0, roll_rate_radps = 0.0;
  double pitch_rad = 0.0, pitch_rate_radps = 0.0;
};

// The JONSWAP spectral density at w (rad/s) for the shape of p, scaled to alpha = 1.
double JonswapShape(const SeaParams& p, double w);

class WaveDeck {
 public:
  // Throws ParameterError for Hs < 0, Tp or a natural frequency not > 0, gamma < 1, fewer than
  // one component or a band that is not 0 < w_min < w_max.
  WaveDeck(const SeaParams& sea, const ShipResponse& ship);

  DeckMotion At(double t_s) const;
  // The wave elevation at the ship's origin, as the ship meets it (no response operator).
  double Elevation(double t_s) const;

  // The components (for tests and documents): frequency, encounter frequency, amplitude.
  struct Component {
    double w = 0.0, we = 0.0, a = 0.0, phase = 0.0;
    // Per axis, the motion is c cos(we t + phase) + s sin(we t + phase).
    double heave_c = 0.0, heave_s = 0.0, roll_c = 0.0, roll_s = 0.0, pitch_c = 0.0, pitch_s = 0.0;
  };
  const std::vector<Component>& components() const { return components_; }
  // The variance of the elevation the sum holds, sum a^2 / 2 (= (Hs / 4)^2).
  double ElevationVariance() const;
  // The variance of the deck's heave, sum (c^2 + s^2) / 2 over the components.
  double HeaveVariance() const;

 private:
  std::vector<Component> components_;
};

}  // namespace shipland::core
