// How each per-step sample type is laid out as a table row: the stamp, then one column per
// number of its field table (dds/fields.hpp: arrays as name_0, name_1, ...; booleans as 0 or
// 1). The recorder writes with it and the export reads back with it.
#pragma once

#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/dds/fields.hpp"

namespace shipland::recording {

template <typename T>
using Field = dds::Field<T>;

template <typename T>
struct Codec {
  std::string table;             // SQLite table name
  std::string topic;             // DDS topic name
  std::string type_name;         // IDL type name
  std::vector<Field<T>> fields;  // those of the type's table that are its columns
};

const Codec<msg::VesselState>& VesselStateCodec();
const Codec<msg::VesselTruth>& VesselTruthCodec();
const Codec<msg::QuadrotorState>& QuadrotorStateCodec();
const Codec<msg::QuadrotorTruth>& QuadrotorTruthCodec();
const Codec<msg::DisturbanceEstimate>& DisturbanceEstimateCodec();
const Codec<msg::ControlCommand>& ControlCommandCodec();
const Codec<msg::LandingStatus>& LandingStatusCodec();

// The codec of a sample type, for templates over the types.
inline const Codec<msg::VesselState>& CodecFor(const msg::VesselState*) {
  return VesselStateCodec();
}
inline const Codec<msg::VesselTruth>& CodecFor(const msg::VesselTruth*) {
  return VesselTruthCodec();
}
inline const Codec<msg::QuadrotorState>& CodecFor(const msg::QuadrotorState*) {
  return QuadrotorStateCodec();
}
inline const Codec<msg::QuadrotorTruth>& CodecFor(const msg::QuadrotorTruth*) {
  return QuadrotorTruthCodec();
}
inline const Codec<msg::DisturbanceEstimate>& CodecFor(const msg::DisturbanceEstimate*) {
  return DisturbanceEstimateCodec();
}
inline const Codec<msg::ControlCommand>& CodecFor(const msg::ControlCommand*) {
  return ControlCommandCodec();
}
inline const Codec<msg::LandingStatus>& CodecFor(const msg::LandingStatus*) {
  return LandingStatusCodec();
}

}  // namespace shipland::recording
