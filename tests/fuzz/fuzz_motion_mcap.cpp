// MCAP motion streams (a ROS 2 bag's Odometry, shipland's export): whatever the bytes, the
// reader returns or throws McapError, the vessel loader returns a stream or throws StreamError,
// and a stream it returns plays (MotionPlayer) to finite values, also past its end (looped).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "shipland/mcap/mcap.hpp"
#include "shipland/vessels/vessel_replay.hpp"

namespace mcap = shipland::mcap;
namespace vessels = shipland::vessels;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  vessels::McapVessel v;
  try {
    v = vessels::McapVesselOf(mcap::ReadBytes(bytes, "fuzz.mcap"), "fuzz.mcap", "");
  } catch (const mcap::McapError&) {
    return 0;
  } catch (const vessels::StreamError&) {
    return 0;
  }
  const auto& s = v.stream;
  if (s.samples.size() < 2) std::abort();  // a replay of fewer must have been refused
  const vessels::MotionPlayer player(s, vessels::Interpolation::kHermite,
                                     vessels::EndPolicy::kLoop);
  const double t0 = s.samples.front().t_s, t1 = s.samples.back().t_s;
  for (int i = 0; i <= 16; ++i) {
    const auto m = player.At(t0 + (t1 - t0) * 1.25 * i / 16.0);
    if (!m) continue;
    for (const double x : {m->z2_m, m->psi2_rad, m->u2_mps, m->v2_mps, m->w2_mps, m->r2_radps,
                           m->roll_rad, m->pitch_rad}) {
      if (!std::isfinite(x)) std::abort();
    }
  }
  return 0;
}
