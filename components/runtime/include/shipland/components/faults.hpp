// The topic faults of a fault schedule (config::FaultSpec: drop, delay, corrupt), applied by
// the component that writes the topic, on the simulated time of each sample: a decorator of
// its writer. Process faults (freeze, kill) and second writers are the launch's
// (launch/supervisor.cpp).
#pragma once

#include <spdlog/spdlog.h>

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/fields.hpp"
#include "shipland/dds/ports.hpp"

namespace shipland::components {

// The fields a corrupt fault can set to NaN, by the recording's column names ("z2_m", "U_0"):
// the floating-point fields of the type's table (dds/fields.hpp), the one field list.
template <typename Sample>
const std::map<std::string, std::function<void(Sample&)>>& NaNFields() {
  static const auto m = [] {
    std::map<std::string, std::function<void(Sample&)>> f;
    for (const dds::Field<Sample>& field : dds::FieldsOf<Sample>()) {
      if (!field.real) continue;
      f[field.name] = [&field](Sample& s) {
        field.set(s, std::numeric_limits<double>::quiet_NaN());
      };
    }
    return f;
  }();
  return m;
}

// "x2_m, y2_m, ..." for messages.
template <typename Sample>
std::string NaNFieldList() {
  std::string out;
  for (const auto& [name, set] : NaNFields<Sample>()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

// A writer that applies the topic faults of a schedule to what passes through it.
template <typename Sample>
class FaultyWriter final : public dds::SampleWriter<Sample> {
 public:
  // Throws config::ConfigError for a corrupt fault naming a field the type does not have.
  FaultyWriter(std::unique_ptr<dds::SampleWriter<Sample>> inner,
               std::vector<config::FaultSpec> faults)
      : inner_(std::move(inner)), faults_(std::move(faults)) {
    for (const auto& f : faults_) {
      if (f.kind == config::FaultSpec::Kind::kCorrupt && NaNFields<Sample>().count(f.field) == 0) {
        throw config::ConfigError(f.where + ": faults: field '" + f.field + "' of " + f.topic +
                                  " cannot be corrupted: must be one of " + NaNFieldList<Sample>());
      }
    }
    active_.assign(faults_.size(), false);
  }

  bool Publish(Sample& sample) override {
    const double t = sample.stamp().sim_time_s();
    bool drop = false;
    double delay = 0.0;
    for (std::size_t i = 0; i < faults_.size(); ++i) {
      const auto& f = faults_[i];
      const bool on = f.Covers(t);
      if (on != active_[i]) {
        spdlog::warn("fault {} {} at step {} ({})", f.Describe(), on ? "begins" : "ends",
                     sample.stamp().seq(), f.where);
        active_[i] = on;
      }
      if (!on) continue;
      switch (f.kind) {
        case config::FaultSpec::Kind::kDrop:
          drop = true;
          break;
        case config::FaultSpec::Kind::kDelay:
          delay = std::max(delay, f.delay_s);
          break;
        case config::FaultSpec::Kind::kCorrupt:
          NaNFields<Sample>().at(f.field)(sample);
          break;
        default:
          break;
      }
    }
    // Held samples whose time has come go first, in order.
    while (!held_.empty() && held_.front().first <= t) {
      inner_->Publish(held_.front().second);
      held_.pop_front();
    }
    if (drop) {
      ++dropped_;
      return true;
    }
    if (delay > 0.0) {
      held_.emplace_back(t + delay, sample);
      return true;
    }
    return inner_->Publish(sample);
  }
  bool WaitForAcknowledgments(double timeout_s) override {
    return inner_->WaitForAcknowledgments(timeout_s);
  }
  const dds::WriterCounters& counters() const override { return inner_->counters(); }
  const std::string& topic() const override { return inner_->topic(); }

 private:
  std::unique_ptr<dds::SampleWriter<Sample>> inner_;
  std::vector<config::FaultSpec> faults_;
  std::vector<bool> active_;
  std::deque<std::pair<double, Sample>> held_;
  std::uint64_t dropped_ = 0;
};

}  // namespace shipland::components
