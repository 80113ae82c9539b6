// Fast DDS's own log output, forwarded into spdlog (warnings and errors by default).
#pragma once

namespace shipland::dds {

// Replaces Fast DDS's stdout consumer with one that writes through spdlog. Call once per
// process, before creating participants.
void ForwardFastDdsLogToSpdlog();

}  // namespace shipland::dds
