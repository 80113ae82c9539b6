#include "shipland/dds/fastdds_log.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstring>
#include <fastdds/dds/log/Log.hpp>
#include <memory>

namespace shipland::dds {

namespace {
class SpdlogConsumer : public eprosima::fastdds::dds::LogConsumer {
 public:
  // Fast DDS 2.9.1's shared-memory transport fills its whole segment once at start (one
  // buffer, to map the pages) and, at the first real allocation, recycles that buffer through
  // the path meant for a full segment, which logs "Buffer is being invalidated, segment_size
  // may be insufficient" although nothing was in use. That first one per process is hidden;
  // any later one is a full segment and stays a warning.
  bool IsInitArtifact(const char* category, const std::string& message) {
    if (std::strcmp(category, "RTPS_TRANSPORT_SHM") != 0 ||
        message.rfind("Buffer is being invalidated", 0) != 0) {
      return false;
    }
    return !shm_invalidation_seen_.exchange(true);
  }

  // DDS Security: a peer's samples that arrive before its keys (the key exchange follows the
  // handshake, and the peer starts writing once its side has matched) cannot be decoded yet;
  // Fast DDS drops them, and reliability sends them again once the keys are in. A secured
  // start logs dozens of these per process.
  static bool IsKeyExchangeTransient(const char* category, const std::string& message) {
    return std::strcmp(category, "SECURITY_CRYPTO") == 0 &&
           message.rfind("No key material yet", 0) == 0;
  }

  // The discovery multicast port of domain d is 7400 + 250 d. Above domain 101 it lies in
  // Linux's default ephemeral range (32768..60999), where any process's outgoing socket may
  // hold it without address reuse; the participant then hears no multicast discovery (a CI
  // run lost a whole launch on domain 200 so).
  static bool IsMulticastPortTaken(const std::string& message) {
    return message.rfind("Metatraffic multicast port", 0) == 0 &&
           message.find("cannot be opened") != std::string::npos;
  }

  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    using Kind = eprosima::fastdds::dds::Log::Kind;
    const char* category = entry.context.category ? entry.context.category : "";
    switch (entry.kind) {
      case Kind::Error:
        spdlog::error("[fastdds {}] {}", category, entry.message);
        break;
      case Kind::Warning:
        if (IsKeyExchangeTransient(category, entry.message)) {
          spdlog::debug("[fastdds {}] {} (a sample ahead of its writer's keys)", category,
                        entry.message);
        } else if (IsInitArtifact(category, entry.message)) {
          spdlog::debug(
              "[fastdds {}] {} (the segment Fast DDS 2.9.1 filled itself at start to map it; "
              "not a lack of space)",
              category, entry.message);
        } else if (IsMulticastPortTaken(entry.message)) {
          spdlog::warn(
              "[fastdds {}] {} (multicast discovery on this domain will not reach this "
              "process; if the port is in the ephemeral range, another socket took it: use a "
              "domain of 1..100, whose ports lie below it)",
              category, entry.message);
        } else {
          spdlog::warn("[fastdds {}] {}", category, entry.message);
        }
        break;
      default:
        spdlog::debug("[fastdds {}] {}", category, entry.message);
        break;
    }
  }

 private:
  std::atomic<bool> shm_invalidation_seen_{false};
};
}  // namespace

void ForwardFastDdsLogToSpdlog() {
  using eprosima::fastdds::dds::Log;
  Log::ClearConsumers();
  Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
  Log::SetVerbosity(Log::Kind::Warning);
}

void StopFastDdsLog() {
  using eprosima::fastdds::dds::Log;
  Log::Flush();
  Log::KillThread();
  Log::ClearConsumers();
}

}  // namespace shipland::dds
