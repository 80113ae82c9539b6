// What the failsafe tests share: the paper's scenario.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "shipland/config/scenario_config.hpp"

namespace shipland::testing {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline const config::ScenarioConfig& Paper() {
  static const config::ScenarioConfig c =
      config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml");
  return c;
}
inline const sim::Scenario& S() {
  return Paper().scenario;
}

}  // namespace shipland::testing
