// Scenario YAML: whatever the bytes, LoadScenarioText returns or throws ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shipland/config/scenario_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)shipland::config::LoadScenarioText(text, "fuzz.yaml");
  } catch (const shipland::config::ConfigError&) {
  }
  return 0;
}
