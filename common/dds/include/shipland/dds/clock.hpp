// The two clocks a sample's stamp names (see idl/ShiplandTypes.idl).
#pragma once

#include <cstdint>

namespace shipland::dds {

std::int64_t SystemNowNs();  // CLOCK_REALTIME, ns since the Unix epoch
std::int64_t SteadyNowNs();  // CLOCK_MONOTONIC of this host, ns

}  // namespace shipland::dds
