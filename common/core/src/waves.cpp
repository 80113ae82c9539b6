#include "shipland/core/waves.hpp"

#include <cmath>
#include <complex>
#include <random>
#include <string>

#include "shipland/core/checks.hpp"

namespace shipland::core {

namespace {

constexpr double kPi = 3.14159265358979323846;

// 53 random bits in [0, 1), as the same seed gives with any standard library.
double Uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * (1.0 / 9007199254740992.0);
}

std::complex<double> Response(const ResponseOperator& h, double we) {
  const double r = we / h.wn_radps;
  return h.gain / std::complex<double>(1.0 - r * r, 2.0 * h.zeta * r);
}

void Check(const SeaParams& p, const ShipResponse& ship) {
  RequireNonNegative("waves.hs_m", p.Hs_m);
  RequirePositive("waves.tp_s", p.Tp_s);
  RequireFinite("waves.heading_deg", p.heading_rad);
  RequireFinite("waves.ship_speed_mps", p.ship_speed_mps);
  RequirePositive("waves.w_min_over_wp", p.w_min_over_wp);
  RequirePositive("waves.g_mps2", p.g_mps2);
  if (!(p.gamma >= 1.0 && p.gamma <= 10.0)) {
    throw ParameterError("waves.peak_enhancement: " + std::to_string(p.gamma) +
                         " is not allowed: must be within [1, 10]");
  }
  if (p.components < 1 || p.components > 5000) {
    throw ParameterError("waves.components: " + std::to_string(p.components) +
                         " is not allowed: must be within [1, 5000]");
  }
  if (!(p.w_max_over_wp > p.w_min_over_wp)) {
    throw ParameterError("waves.w_max_over_wp: " + std::to_string(p.w_max_over_wp) +
                         " is not allowed: must be above w_min_over_wp");
  }
  for (const auto& [name, h] :
       {std::pair<const char*, const ResponseOperator&>{"heave", ship.heave},
        {"roll", ship.roll},
        {"pitch", ship.pitch}}) {
    RequirePositive((std::string("waves.response.") + name + ".natural_frequency_radps").c_str(),
                    h.wn_radps);
    RequireNonNegative((std::string("waves.response.") + name + ".damping_ratio").c_str(), h.zeta);
    RequireNonNegative((std::string("waves.response.") + name + ".gain").c_str(), h.gain);
  }
}

}  // namespace

double JonswapShape(const SeaParams& p, double w) {
  if (!(w > 0.0)) return 0.0;
  const double wp = 2.0 * kPi / p.Tp_s;
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double r = std::exp(-(w - wp) * (w - wp) / (2.0 * sigma * sigma * wp * wp));
  const double g2 = p.g_mps2 * p.g_mps2;
  return g2 * std::pow(w, -5.0) * std::exp(-1.25 * std::pow(wp / w, 4.0)) * std::pow(p.gamma, r);
}

WaveDeck::WaveDeck(const SeaParams& sea, const ShipResponse& ship) {
  Check(sea, ship);
  const double wp = 2.0 * kPi / sea.Tp_s;
  const double w_lo = sea.w_min_over_wp * wp;
  const double dw = (sea.w_max_over_wp - sea.w_min_over_wp) * wp / sea.components;
  std::mt19937_64 engine(sea.seed);
  components_.resize(static_cast<std::size_t>(sea.components));
  double variance = 0.0;
  for (int i = 0; i < sea.components; ++i) {
    Component& c = components_[static_cast<std::size_t>(i)];
    // A frequency drawn within its bin (the sum does not repeat) and a phase.
    c.w = w_lo + (static_cast<double>(i) + Uniform01(engine)) * dw;
    c.phase = 2.0 * kPi * Uniform01(engine);
    c.a = std::sqrt(2.0 * JonswapShape(sea, c.w) * dw);
    variance += 0.5 * c.a * c.a;
  }
  // alpha: the sum holds (Hs / 4)^2 exactly.
  const double scale = variance > 0.0 ? (sea.Hs_m / 4.0) / std::sqrt(variance) : 0.0;
  const double cb = std::cos(sea.heading_rad), sb = std::sin(sea.heading_rad);
  for (Component& c : components_) {
    c.a *= scale;
    // Deep water: k = w^2 / g; met at we = w - k U cos(beta) with beta from the bow (head
    // seas, beta = pi, raise it).
    const double k = c.w * c.w / sea.g_mps2;
    c.we = c.w - k * sea.ship_speed_mps * cb;
    // Complex excitations: the elevation a e^{i theta}; the slope along and across the ship a
    // quarter period after it, k a (cos beta, sin beta) sin(theta).
    std::complex<double> heave(c.a, 0.0), along(0.0, -k * c.a * cb), across(0.0, -k * c.a * sb);
    if (c.we < 0.0) {  // overtaking the waves: the same motion at |we| with the phase turned
      c.we = -c.we;
      c.phase = -c.phase;
      heave = std::conj(heave);
      along = std::conj(along);
      across = std::conj(across);
    }
    // Re{X e^{i theta}} = Re(X) cos(theta) - Im(X) sin(theta).
    const auto put = [](std::complex<double> x, double& cc, double& ss) {
      cc = x.real();
      ss = -x.imag();
    };
    put(Response(ship.heave, c.we) * heave, c.heave_c, c.heave_s);
    put(Response(ship.roll, c.we) * across, c.roll_c, c.roll_s);
    put(Response(ship.pitch, c.we) * along, c.pitch_c, c.pitch_s);
  }
}

DeckMotion WaveDeck::At(double t_s) const {
  DeckMotion d;
  for (const Component& c : components_) {
    const double th = c.we * t_s + c.phase;
    const double co = std::cos(th), si = std::sin(th);
    const double heave = c.heave_c * co + c.heave_s * si;
    d.heave_m += heave;
    d.heave_rate_mps += c.we * (c.heave_s * co - c.heave_c * si);
    d.heave_acc_mps2 -= c.we * c.we * heave;
    d.roll_rad += c.roll_c * co + c.roll_s * si;
    d.roll_rate_radps += c.we * (c.roll_s * co - c.roll_c * si);
    d.pitch_rad += c.pitch_c * co + c.pitch_s * si;
    d.pitch_rate_radps += c.we * (c.pitch_s * co - c.pitch_c * si);
  }
  return d;
}

double WaveDeck::Elevation(double t_s) const {
  double eta = 0.0;
  for (const Component& c : components_) eta += c.a * std::cos(c.we * t_s + c.phase);
  return eta;
}

double WaveDeck::ElevationVariance() const {
  double v = 0.0;
  for (const Component& c : components_) v += 0.5 * c.a * c.a;
  return v;
}

double WaveDeck::HeaveVariance() const {
  double v = 0.0;
  for (const Component& c : components_) v += 0.5 * (c.heave_c * c.heave_c + c.heave_s * c.heave_s);
  return v;
}

}  // namespace shipland::core
