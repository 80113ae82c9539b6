// Latency histograms that a component fills on its hot paths and summarises once a second in
// its ComponentStatus: log-spaced buckets, ten per decade from 1 us to 10 s, so that a p99 read
// back from the counts is within one bucket (26%) and the exact max rides along. Sums of
// histograms give the figures over any window (the monitor's), which percentiles cannot.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

namespace shipland::dds {

// Bucket 0: below 1 us (and negative, possible across hosts with skewed clocks). Bucket i in
// 1..70: [10^((i-1)/10), 10^(i/10)) us. Bucket 71: 10 s and above. Matches the IDL's arrays.
constexpr int kLatencyBuckets = 72;
using LatencyCounts = std::array<std::uint32_t, kLatencyBuckets>;

// Upper bound of bucket i in microseconds (infinity for the last).
inline double LatencyBucketUpperUs(int i) {
  if (i >= kLatencyBuckets - 1) return std::numeric_limits<double>::infinity();
  return std::pow(10.0, i / 10.0);
}

inline int LatencyBucketOf(double us) {
  if (!(us >= 1.0)) return 0;  // also NaN
  const int i = 1 + static_cast<int>(std::floor(10.0 * std::log10(us)));
  return std::min(i, kLatencyBuckets - 1);
}

// The q-quantile (0..1) of what counts holds, interpolated geometrically inside its bucket and
// never above max_us; 0 when counts is empty.
inline double LatencyQuantileUs(const LatencyCounts& counts, double q, double max_us) {
  std::uint64_t total = 0;
  for (auto c : counts) total += c;
  if (total == 0) return 0.0;
  const double rank = q * static_cast<double>(total);
  std::uint64_t below = 0;
  for (int i = 0; i < kLatencyBuckets; ++i) {
    if (counts[i] == 0) continue;
    if (static_cast<double>(below + counts[i]) >= rank) {
      const double f = std::clamp((rank - static_cast<double>(below)) / counts[i], 0.0, 1.0);
      double v;
      if (i == 0) {
        v = f;  // [0, 1) us
      } else if (i == kLatencyBuckets - 1) {
        v = max_us;
      } else {
        const double lo = LatencyBucketUpperUs(i - 1), hi = LatencyBucketUpperUs(i);
        v = lo * std::pow(hi / lo, f);
      }
      return std::min(v, max_us);
    }
    below += counts[i];
  }
  return max_us;
}

// What one status period saw.
struct LatencyWindow {
  LatencyCounts counts{};
  double max_us = 0.0;  // 0 when empty
  bool cross_host = false;
  std::uint64_t total = 0;  // recorded since start
};

// Filled from any thread without locks or allocation; drained by the status thread.
class LatencyHistogram {
 public:
  void Record(std::int64_t ns, bool cross_host) {
    counts_[LatencyBucketOf(static_cast<double>(ns) / 1e3)].fetch_add(1, std::memory_order_relaxed);
    std::int64_t seen = max_ns_.load(std::memory_order_relaxed);
    while (ns > seen && !max_ns_.compare_exchange_weak(seen, ns, std::memory_order_relaxed)) {
    }
    if (cross_host) cross_host_.store(true, std::memory_order_relaxed);
    total_.fetch_add(1, std::memory_order_relaxed);
  }

  // The counts since the previous call; starts a new period.
  LatencyWindow Drain() {
    LatencyWindow w;
    std::uint64_t n = 0;
    for (int i = 0; i < kLatencyBuckets; ++i) {
      w.counts[i] = counts_[i].exchange(0, std::memory_order_relaxed);
      n += w.counts[i];
    }
    const std::int64_t max_ns =
        max_ns_.exchange(std::numeric_limits<std::int64_t>::min(), std::memory_order_relaxed);
    w.max_us = n > 0 ? static_cast<double>(max_ns) / 1e3 : 0.0;
    w.cross_host = cross_host_.exchange(false, std::memory_order_relaxed);
    w.total = total_.load(std::memory_order_relaxed);
    return w;
  }

 private:
  std::array<std::atomic<std::uint32_t>, kLatencyBuckets> counts_{};
  std::atomic<std::int64_t> max_ns_{std::numeric_limits<std::int64_t>::min()};
  std::atomic<bool> cross_host_{false};
  std::atomic<std::uint64_t> total_{0};
};

}  // namespace shipland::dds
