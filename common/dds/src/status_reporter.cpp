#include "shipland/dds/status_reporter.hpp"

#include <unistd.h>

#include "shipland/dds/clock.hpp"
#include "shipland/dds/transport.hpp"

namespace shipland::dds {

StatusReporter::StatusReporter(std::unique_ptr<SampleWriter<msg::ComponentStatus>> writer,
                               std::string name, std::string host, std::string scenario_digest,
                               std::uint16_t instance)
    : writer_(std::move(writer)),
      name_(std::move(name)),
      host_(std::move(host)),
      digest_(std::move(scenario_digest)),
      instance_(instance) {}

void StatusReporter::Publish(msg::ComponentState state,
                             const std::function<void(msg::ComponentStatus&)>& fill) {
  if (!writer_) return;
  msg::ComponentStatus s;
  s.component_name(name_);
  s.instance(instance_);
  s.host(host_);
  s.pid(static_cast<std::int32_t>(getpid()));
  s.publish_system_ns(SystemNowNs());
  s.scenario_digest(digest_);
  s.cpu_time_s(ProcessCpuTimeS());
  s.state(state);
  if (fill) fill(s);
  writer_->Publish(s);
}

}  // namespace shipland::dds
