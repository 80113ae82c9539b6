#include "shipland/dds/clock.hpp"

#include <time.h>

namespace shipland::dds {

namespace {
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
  return Now(CLOCK_MONOTONIC);
}

}  // namespace shipland::dds
