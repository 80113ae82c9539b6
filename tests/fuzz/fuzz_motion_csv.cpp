// CSV motion logs: whatever the bytes, ParseMotionCsv returns a stream or throws StreamError,
// and a stream it returns plays (MotionPlayer) to finite values, also past its end (looped).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "shipland/vessels/motion_stream.hpp"

namespace vessels = shipland::vessels;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vessels::MotionStream s;
  try {
    s = vessels::ParseMotionCsv(text, "fuzz.csv");
  } catch (const vessels::StreamError&) {
    return 0;
  }
  if (s.samples.empty()) std::abort();  // a stream without samples must have been refused
  for (const auto interpolation :
       {vessels::Interpolation::kLinear, vessels::Interpolation::kHermite}) {
    const vessels::MotionPlayer player(s, interpolation, vessels::EndPolicy::kLoop);
    const double t0 = s.samples.front().t_s, t1 = s.samples.back().t_s;
    for (int i = 0; i <= 16; ++i) {
      const auto m = player.At(t0 + (t1 - t0) * 1.25 * i / 16.0);
      if (!m) continue;
      const double v[] = {m->z2_m, m->psi2_rad, m->u2_mps, m->v2_mps, m->w2_mps, m->r2_radps};
      for (const double x : v) {
        if (!std::isfinite(x)) std::abort();
      }
    }
  }
  return 0;
}
