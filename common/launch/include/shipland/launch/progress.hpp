// Progress of a long run on stderr: a line rewritten in place on a terminal, one line per
// tenth of the work otherwise (so logs stay short).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace shipland::launch {

class Progress {
 public:
  Progress(std::string label, std::int64_t total, bool enabled);
  void Update(std::int64_t done);
  void Finish();

 private:
  std::string label_;
  std::int64_t total_;
  bool enabled_;
  bool tty_;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace shipland::launch
