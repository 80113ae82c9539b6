// Helpers the component mains share: the seq of a mailbox's newest sample, and pacing on the
// steady clock for realtime mode.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <thread>

#include "shipland/dds/endpoints.hpp"

namespace shipland::components {

// Seq of the newest sample in the reader's mailbox, or -1 if none arrived yet.
template <typename Reader>
std::int64_t LatestSeq(Reader& r) {
  const auto latest = r.mailbox().Latest();
  return latest ? static_cast<std::int64_t>(latest->sample.stamp().seq()) : -1;
}

// Ticks at a fixed period on the steady clock; a late tick is not made up for twice.
class Pacer {
 public:
  explicit Pacer(double period_s)
      : period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(period_s))),
        next_(std::chrono::steady_clock::now()) {}
  void Wait() {
    std::this_thread::sleep_until(next_);
    next_ += period_;
  }

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point next_;
};

}  // namespace shipland::components
