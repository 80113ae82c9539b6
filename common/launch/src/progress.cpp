#include "shipland/launch/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace shipland::launch {

Progress::Progress(std::string label, std::int64_t total, bool enabled)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::Update(std::int64_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double frac = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r%s %5.1f%%  %.1f s elapsed", label_.c_str(), 100.0 * frac, elapsed);
    std::fflush(stderr);
  } else {
    const int tenth = static_cast<int>(frac * 10.0);
    if (tenth == last_tenth_) return;
    last_tenth_ = tenth;
    std::fprintf(stderr, "%s %3d%%  %.1f s elapsed\n", label_.c_str(), tenth * 10, elapsed);
  }
}

void Progress::Finish() {
  if (!enabled_) return;
  Update(total_);
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace shipland::launch
