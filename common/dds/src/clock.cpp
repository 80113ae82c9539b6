#include "shipland/dds/clock.hpp"

#include <time.h>

#include <atomic>
#include <cerrno>

namespace shipland::dds {

namespace {
std::atomic<SteadyClock*> g_clock{nullptr};

std::int64_t Now(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

std::int64_t SystemNowNs() {
  return Now(CLOCK_REALTIME);
}

std::int64_t SteadyNowNs() {
  SteadyClock* c = g_clock.load(std::memory_order_acquire);
  return c != nullptr ? c->NowNs() : Now(CLOCK_MONOTONIC);
}

void SetSteadyClock(SteadyClock* clock) {
  g_clock.store(clock, std::memory_order_release);
}

void SleepUntilSteadyNs(std::int64_t t_ns) {
  if (SteadyClock* c = g_clock.load(std::memory_order_acquire)) {
    c->SleepUntilNs(t_ns);
    return;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(t_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace shipland::dds
