// The two clocks a sample's stamp names (see idl/ShiplandTypes.idl), and the steady clock
// every realtime decision of shipland reads: stamps, ages, freshness, pacing. A unit test may
// put a manual clock in its place for the whole process (SetSteadyClock), so that the realtime
// rules run exactly over the loopback bus; nothing else ever replaces it.
#pragma once

#include <cstdint>

namespace shipland::dds {

std::int64_t SystemNowNs();  // CLOCK_REALTIME, ns since the Unix epoch
std::int64_t SteadyNowNs();  // CLOCK_MONOTONIC of this host (or the clock set below), ns

// A steady clock in place of the host's.
class SteadyClock {
 public:
  virtual ~SteadyClock() = default;
  virtual std::int64_t NowNs() = 0;
  // Returns when NowNs() >= t_ns, or earlier (at most a few ms of real time later): callers
  // check the time again, and whether they are asked to stop.
  virtual void SleepUntilNs(std::int64_t t_ns) = 0;
};
// Every later SteadyNowNs and SleepUntilSteadyNs reads clock; nullptr: the host's again.
// clock must outlive its use.
void SetSteadyClock(SteadyClock* clock);
// Sleeps until SteadyNowNs() >= t_ns.
void SleepUntilSteadyNs(std::int64_t t_ns);
// A duration in seconds (a scenario's timeouts) as steady-clock nanoseconds.
inline std::int64_t SecondsToNs(double s) {
  return static_cast<std::int64_t>(s * 1e9);
}

}  // namespace shipland::dds
