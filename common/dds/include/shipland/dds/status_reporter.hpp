// What every shipland process says of itself in ComponentStatus (the components and the
// recorder alike): who it is, where, since when, which scenario it read and its CPU time; each
// completes the sample with its own outputs, inputs and figures.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ShiplandTypes.h"
#include "shipland/dds/ports.hpp"

namespace shipland::dds {

class StatusReporter {
 public:
  StatusReporter(std::unique_ptr<SampleWriter<msg::ComponentStatus>> writer, std::string name,
                 std::string host, std::string scenario_digest, std::uint16_t instance = 0);
  // One ComponentStatus in state: the common fields, then fill(s) for the rest.
  void Publish(msg::ComponentState state, const std::function<void(msg::ComponentStatus&)>& fill);
  bool WaitForAcknowledgments(double timeout_s) {
    return writer_->WaitForAcknowledgments(timeout_s);
  }
  const std::string& name() const { return name_; }
  // The writer goes (before the participant it was made on).
  void Close() { writer_.reset(); }

 private:
  std::unique_ptr<SampleWriter<msg::ComponentStatus>> writer_;
  std::string name_, host_, digest_;
  std::uint16_t instance_;
};

}  // namespace shipland::dds
