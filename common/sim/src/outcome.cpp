#include "shipland/sim/outcome.hpp"

#include <cmath>

#include "shipland/sim/simulator.hpp"

namespace shipland::sim {

LandingOutcome FlyLanding(const Scenario& s, double settle_s) {
  LandingOutcome o;
  Simulator simulator(s);
  std::int64_t steps = 0, saturated = 0, thrust = 0;
  bool finite = true;
  for (;;) {
    const StepRecord& r = simulator.record();
    ++steps;
    if (r.control.saturated_mask != 0) ++saturated;
    if ((r.control.saturated_mask & 1) != 0) ++thrust;
    if (!r.quadrotor.p_E_m.allFinite() || !r.control.U.allFinite()) finite = false;
    o.flown_s = r.t_s;
    const auto& t = simulator.touchdown();
    if (!finite || simulator.Done() || (t && r.t_s >= t->t_s + settle_s)) break;
    simulator.Advance();
  }
  const ControllerRole::Stats& cs = simulator.controller_stats();
  o.descents = cs.descents;
  o.wave_offs = cs.wave_offs;
  o.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(steps);
  o.thrust_saturated_fraction = static_cast<double>(thrust) / static_cast<double>(steps);
  o.touchdown = simulator.touchdown();
  if (o.touchdown) o.time_to_land_s = o.touchdown->t_s;
  if (!finite) {
    o.failure = "not finite at t = " + std::to_string(o.flown_s) + " s";
  } else if (cs.diverged_at_step >= 0) {
    o.failure = "diverged: " + cs.diverged_why;
  } else if (!o.touchdown) {
    o.failure = s.gear.on ? "no touchdown" : "no gear (quadrotor.gear)";
  } else if (!o.touchdown->within_limits()) {
    o.failure = o.touchdown->outside;
  }
  o.success = o.failure.empty();
  return o;
}

}  // namespace shipland::sim
