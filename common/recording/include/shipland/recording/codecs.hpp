// How each per-step sample type is laid out as a table row: the stamp, then one column per
// number (arrays as name_0, name_1, ...; booleans as 0 or 1). The one place that knows the
// field lists; the recorder writes with it and the export reads back with it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ShiplandTypes.h"

namespace shipland::recording {

template <typename T>
struct Field {
  std::string name;
  std::function<double(const T&)> get;
  std::function<void(T&, double)> set;
};

template <typename T>
struct Codec {
  std::string table;      // SQLite table name
  std::string topic;      // DDS topic name
  std::string type_name;  // IDL type name
  std::vector<Field<T>> fields;
};

const Codec<msg::VesselState>& VesselStateCodec();
const Codec<msg::VesselTruth>& VesselTruthCodec();
const Codec<msg::QuadrotorState>& QuadrotorStateCodec();
const Codec<msg::QuadrotorTruth>& QuadrotorTruthCodec();
const Codec<msg::DisturbanceEstimate>& DisturbanceEstimateCodec();
const Codec<msg::ControlCommand>& ControlCommandCodec();
const Codec<msg::LandingStatus>& LandingStatusCodec();

}  // namespace shipland::recording
