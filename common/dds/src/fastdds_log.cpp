#include "shipland/dds/fastdds_log.hpp"

#include <spdlog/spdlog.h>

#include <fastdds/dds/log/Log.hpp>
#include <memory>

namespace shipland::dds {

namespace {
class SpdlogConsumer : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    using Kind = eprosima::fastdds::dds::Log::Kind;
    const char* category = entry.context.category ? entry.context.category : "";
    switch (entry.kind) {
      case Kind::Error:
        spdlog::error("[fastdds {}] {}", category, entry.message);
        break;
      case Kind::Warning:
        spdlog::warn("[fastdds {}] {}", category, entry.message);
        break;
      default:
        spdlog::debug("[fastdds {}] {}", category, entry.message);
        break;
    }
  }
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
