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
#include "shipland/dds/ports.hpp"

namespace shipland::components {

// The fields a corrupt fault can set to NaN, by the recording's column names ("z2_m", "U_0").
template <typename Sample>
const std::map<std::string, std::function<void(Sample&)>>& NaNFields();

namespace detail {
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
template <typename Sample, typename Ref>
void AddArrayNaN(std::map<std::string, std::function<void(Sample&)>>& m, const std::string& name,
                 std::size_t n, Ref ref) {
  for (std::size_t i = 0; i < n; ++i) {
    m[name + "_" + std::to_string(i)] = [ref, i](Sample& s) { ref(s)[i] = kNaN; };
  }
}
}  // namespace detail

template <>
inline const std::map<std::string, std::function<void(msg::VesselState&)>>& NaNFields() {
  using T = msg::VesselState;
  static const std::map<std::string, std::function<void(T&)>> m = {
      {"x2_m", [](T& s) { s.x2_m(detail::kNaN); }},
      {"y2_m", [](T& s) { s.y2_m(detail::kNaN); }},
      {"z2_m", [](T& s) { s.z2_m(detail::kNaN); }},
      {"psi2_rad", [](T& s) { s.psi2_rad(detail::kNaN); }},
      {"u2_mps", [](T& s) { s.u2_mps(detail::kNaN); }},
      {"v2_mps", [](T& s) { s.v2_mps(detail::kNaN); }},
      {"w2_mps", [](T& s) { s.w2_mps(detail::kNaN); }},
      {"r2_radps", [](T& s) { s.r2_radps(detail::kNaN); }},
      {"heave_acc_mps2", [](T& s) { s.heave_acc_mps2(detail::kNaN); }},
      {"yaw_acc_radps2", [](T& s) { s.yaw_acc_radps2(detail::kNaN); }}};
  return m;
}

template <>
inline const std::map<std::string, std::function<void(msg::QuadrotorState&)>>& NaNFields() {
  using T = msg::QuadrotorState;
  static const auto m = [] {
    std::map<std::string, std::function<void(T&)>> f;
    detail::AddArrayNaN<T>(
        f, "p_E_m", 3, [](T & s) -> auto& { return s.p_E_m(); });
    detail::AddArrayNaN<T>(
        f, "eta_rad", 3, [](T & s) -> auto& { return s.eta_rad(); });
    detail::AddArrayNaN<T>(
        f, "V_B_mps", 3, [](T & s) -> auto& { return s.V_B_mps(); });
    detail::AddArrayNaN<T>(
        f, "Omega_B_radps", 3, [](T & s) -> auto& { return s.Omega_B_radps(); });
    return f;
  }();
  return m;
}

template <>
inline const std::map<std::string, std::function<void(msg::DisturbanceEstimate&)>>& NaNFields() {
  using T = msg::DisturbanceEstimate;
  static const auto m = [] {
    std::map<std::string, std::function<void(T&)>> f;
    detail::AddArrayNaN<T>(
        f, "Dhat", 4, [](T & s) -> auto& { return s.Dhat(); });
    detail::AddArrayNaN<T>(
        f, "z", 4, [](T & s) -> auto& { return s.z(); });
    return f;
  }();
  return m;
}

template <>
inline const std::map<std::string, std::function<void(msg::ControlCommand&)>>& NaNFields() {
  using T = msg::ControlCommand;
  static const auto m = [] {
    std::map<std::string, std::function<void(T&)>> f;
    detail::AddArrayNaN<T>(
        f, "U0", 4, [](T & s) -> auto& { return s.U0(); });
    detail::AddArrayNaN<T>(
        f, "U", 4, [](T & s) -> auto& { return s.U(); });
    detail::AddArrayNaN<T>(
        f, "M_B_Nm", 3, [](T & s) -> auto& { return s.M_B_Nm(); });
    f["F_total_N"] = [](T& s) { s.F_total_N(detail::kNaN); };
    return f;
  }();
  return m;
}

template <>
inline const std::map<std::string, std::function<void(msg::LandingStatus&)>>& NaNFields() {
  using T = msg::LandingStatus;
  static const auto m = [] {
    std::map<std::string, std::function<void(T&)>> f;
    detail::AddArrayNaN<T>(
        f, "e1", 4, [](T & s) -> auto& { return s.e1(); });
    detail::AddArrayNaN<T>(
        f, "e2", 4, [](T & s) -> auto& { return s.e2(); });
    return f;
  }();
  return m;
}

template <>
inline const std::map<std::string, std::function<void(msg::VesselTruth&)>>& NaNFields() {
  static const std::map<std::string, std::function<void(msg::VesselTruth&)>> m;
  return m;
}
template <>
inline const std::map<std::string, std::function<void(msg::QuadrotorTruth&)>>& NaNFields() {
  static const std::map<std::string, std::function<void(msg::QuadrotorTruth&)>> m;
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
