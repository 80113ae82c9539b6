// Deployment manifests: whatever the bytes, LoadDeploymentText returns or throws ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shipland/config/deployment.hpp"
#include "shipland/config/scenario_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)shipland::config::LoadDeploymentText(text, "fuzz-deploy.yaml");
  } catch (const shipland::config::ConfigError&) {
  }
  return 0;
}
