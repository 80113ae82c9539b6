#include <spdlog/spdlog.h>

#include "shipland/dds/participant.hpp"
#include "shipland/security/security.hpp"

namespace shipland::security {

std::string Enable(const std::string& dir, const std::string& host, const std::string& identity,
                   Mode mode) {
  const std::string host_dir = HostDirectory(dir, host);
  const Credentials c = Load(host_dir, identity, mode);
  dds::SetParticipantProperties(ParticipantProperties(c), c.peers);
  spdlog::debug("DDS Security on ({}): identity {} from {}", ToString(mode), identity, host_dir);
  return host_dir;
}

}  // namespace shipland::security
