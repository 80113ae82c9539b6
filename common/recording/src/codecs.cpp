#include "shipland/recording/codecs.hpp"

#include "shipland/dds/topics.hpp"

namespace shipland::recording {

namespace {

namespace topics = shipland::dds::topics;

template <typename T>
Codec<T> Make(const char* table, const char* topic, const char* type_name) {
  Codec<T> c{table, topic, type_name, {}};
  for (const auto& f : dds::FieldsOf<T>()) {
    if (f.column) c.fields.push_back(f);
  }
  return c;
}

}  // namespace

const Codec<msg::VesselState>& VesselStateCodec() {
  static const auto c =
      Make<msg::VesselState>("vessel_state", topics::kVesselState, "shipland::msg::VesselState");
  return c;
}

const Codec<msg::VesselTruth>& VesselTruthCodec() {
  static const auto c =
      Make<msg::VesselTruth>("vessel_truth", topics::kVesselTruth, "shipland::msg::VesselTruth");
  return c;
}

const Codec<msg::QuadrotorState>& QuadrotorStateCodec() {
  static const auto c = Make<msg::QuadrotorState>("quadrotor_state", topics::kQuadrotorState,
                                                  "shipland::msg::QuadrotorState");
  return c;
}

const Codec<msg::QuadrotorTruth>& QuadrotorTruthCodec() {
  static const auto c = Make<msg::QuadrotorTruth>("quadrotor_truth", topics::kQuadrotorTruth,
                                                  "shipland::msg::QuadrotorTruth");
  return c;
}

const Codec<msg::DisturbanceEstimate>& DisturbanceEstimateCodec() {
  static const auto c = Make<msg::DisturbanceEstimate>(
      "disturbance_estimate", topics::kDisturbanceEstimate, "shipland::msg::DisturbanceEstimate");
  return c;
}

const Codec<msg::ControlCommand>& ControlCommandCodec() {
  static const auto c = Make<msg::ControlCommand>("control_command", topics::kControlCommand,
                                                  "shipland::msg::ControlCommand");
  return c;
}

const Codec<msg::LandingStatus>& LandingStatusCodec() {
  static const auto c = Make<msg::LandingStatus>("landing_status", topics::kLandingStatus,
                                                 "shipland::msg::LandingStatus");
  return c;
}

}  // namespace shipland::recording
