// Fast DDS's own log output, forwarded into spdlog (warnings and errors by default).
#pragma once

namespace shipland::dds {

// Replaces Fast DDS's stdout consumer with one that writes through spdlog. Call once per
// process, before creating participants.
void ForwardFastDdsLogToSpdlog();

// Forwards what Fast DDS still holds, then stops its log thread and drops the consumer. Call
// after the last participant is gone and before the process exits, so that no entry reaches
// spdlog while static objects are being destroyed.
void StopFastDdsLog();

// Calls StopFastDdsLog when it goes out of scope (declare it before the participants).
struct FastDdsLogGuard {
  FastDdsLogGuard() { ForwardFastDdsLogToSpdlog(); }
  ~FastDdsLogGuard() { StopFastDdsLog(); }
  FastDdsLogGuard(const FastDdsLogGuard&) = delete;
  FastDdsLogGuard& operator=(const FastDdsLogGuard&) = delete;
};

}  // namespace shipland::dds
