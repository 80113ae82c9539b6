#include "shipland/sim/outcome.hpp"

#include <cmath>

#include "shipland/sim/simulator.hpp"
#include "shipland/sim/summary.hpp"

namespace shipland::sim {

LandingOutcome FlyLanding(const Scenario& s, double settle_s) {
  LandingOutcome o;
  Simulator simulator(s);
  // The figures summary.json has: the saturated fractions, the first step not finite.
  SummaryAccumulator summary(SummaryOptions{});
  for (;;) {
    const StepRecord& r = simulator.record();
    summary.Add(r);
    o.flown_s = r.t_s;
    const auto& t = simulator.touchdown();
    if (!summary.Result().finite || simulator.Done() || (t && r.t_s >= t->t_s + settle_s)) break;
    simulator.Advance();
  }
  const Summary sum = summary.Result();
  const bool finite = sum.finite;
  const ControllerRole::Stats& cs = simulator.controller_stats();
  o.descents = cs.descents;
  o.wave_offs = cs.wave_offs;
  o.saturated_fraction = sum.saturated_fraction;
  o.thrust_saturated_fraction = sum.saturated_fraction_per_input[0];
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
