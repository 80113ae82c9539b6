// The Fast DDS XML profiles of one host of a deployment: the project's QoS file with that host's
// transport and discovery written into it, so that every process of the host (launcher,
// components, recorder, a monitor) loads the same profiles by the same names.
#pragma once

#include <string>

#include "shipland/config/deployment.hpp"

namespace shipland::launch {

// The IPv4 address a host of the manifest is reached at: its address:, or the address of its
// interface: on this machine. Empty when it names neither. Throws std::runtime_error when the
// interface does not exist here or has no IPv4 address.
std::string HostAddress(const config::HostConfig& h);

// The GUID prefix Fast DDS gives the discovery server of id 0 (`fastdds discovery -i 0`).
inline constexpr const char* kDiscoveryServerPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

// Writes base_xml with the host's choices applied to out_xml (the UDP transport is not restricted
// to the host's address: a white list was seen to stop discovery-server clients from discovering
// anything, so Fast DDS uses every interface):
//  - transport shm+udp: the shared-memory transport (16 MiB segment) added beside UDP;
//    data-sharing stays OFF in every profile, as in the base file;
//  - discovery server: every participant a CLIENT of the server at server_address:port.
// Throws std::runtime_error if the base file cannot be read or lacks shipland's profiles.
void WriteHostProfiles(const std::string& base_xml, const config::HostConfig& h,
                       const std::string& server_address, const std::string& out_xml);

// True when the host needs profiles of its own (anything but the defaults of the base file).
bool NeedsOwnProfiles(const config::HostConfig& h);

}  // namespace shipland::launch
