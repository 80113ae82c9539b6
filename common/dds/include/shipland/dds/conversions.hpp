// IDL samples <-> core types, in one place. Every conversion is exact (doubles copied).
#pragma once

#include "ShiplandTypes.h"
#include "shipland/core/controller.hpp"
#include "shipland/core/disturbances.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/relative_model.hpp"
#include "shipland/core/vessel.hpp"
#include "shipland/sim/roles.hpp"

namespace shipland::dds {

// "starting", "running", "degraded" or "stopped".
const char* ComponentStateName(msg::ComponentState state);

// Fills seq and simulated time, and the publish times from this host's clocks.
void StampNow(msg::StepStamp& stamp, std::uint64_t seq, double sim_time_s);

msg::VesselState ToMsg(const core::VesselState& s, const core::VesselKinematics& k);
core::VesselState VesselStateFromMsg(const msg::VesselState& m);
core::VesselKinematics VesselKinematicsFromMsg(const msg::VesselState& m);

msg::QuadrotorState ToMsg(const core::QuadrotorState& s);
core::QuadrotorState QuadrotorStateFromMsg(const msg::QuadrotorState& m);

msg::ControlCommand ToMsg(const core::ControlOutput& c, const core::QuadrotorInput& in);
core::ControlOutput ControlOutputFromMsg(const msg::ControlCommand& m);  // U0, U, mask
core::QuadrotorInput QuadrotorInputFromMsg(const msg::ControlCommand& m);

msg::DisturbanceEstimate ToMsg(const core::Vec4& Dhat, const core::Vec4& z);
core::Vec4 DhatFromMsg(const msg::DisturbanceEstimate& m);
core::Vec4 DhatFromMsg(const msg::LandingStatus& m);  // the estimate the law used

msg::VesselTruth ToMsg(const core::VesselDisturbanceTerms& d);
core::VesselDisturbanceTerms VesselTruthFromMsg(const msg::VesselTruth& m);
core::DeckSensorError SensorErrorFromMsg(const msg::VesselTruth& m);
msg::QuadrotorTruth ToMsg(const core::QuadrotorDisturbanceTerms& d);
core::QuadrotorDisturbanceTerms QuadrotorTruthFromMsg(const msg::QuadrotorTruth& m);

// A role's outputs as the samples of its topics, stamped now with the step and its time.
// QuadrotorState.command_seq is all ones while the plant holds no command (kNoCommand).
inline constexpr std::uint64_t kNoCommandSeq = ~std::uint64_t{0};
// The state samples carry the simulation truth (the recorder stores it as the truth tables).
msg::VesselState StateMsgOf(const sim::VesselSample& v);
msg::QuadrotorState StateMsgOf(const sim::QuadrotorSample& q);
// The truth a state sample carries, as the recording's truth table row of the same step.
msg::VesselTruth TruthOf(const msg::VesselState& m);
msg::QuadrotorTruth TruthOf(const msg::QuadrotorState& m);
msg::DisturbanceEstimate EstimateMsgOf(const sim::EstimateSample& e);
msg::ControlCommand CommandMsgOf(const sim::CommandSample& c);
msg::LandingStatus StatusMsgOf(const sim::CommandSample& c);
// A touchdown as the Touchdown sample (publish_system_ns for the writer to set).
msg::Touchdown TouchdownMsgOf(const sim::TouchdownSample& t);
// A QuadrotorState as the plant role's sample (with the truth it carries).
sim::QuadrotorSample QuadrotorSampleFromMsg(const msg::QuadrotorState& m);
// What a sample carries of the role's sample (a command's U0, U, mask and input).
sim::VesselSample VesselSampleFromMsg(const msg::VesselState& m);
sim::EstimateSample EstimateSampleFromMsg(const msg::DisturbanceEstimate& m);
sim::CommandSample CommandSampleFromMsg(const msg::ControlCommand& m);
// A received sample into its topic's slot of a step (sim::StepSamples).
inline void PutInto(const msg::VesselState& m, sim::StepSamples& s) {
  s.vessel = VesselSampleFromMsg(m);
}
inline void PutInto(const msg::QuadrotorState& m, sim::StepSamples& s) {
  s.quadrotor = QuadrotorSampleFromMsg(m);
}
inline void PutInto(const msg::DisturbanceEstimate& m, sim::StepSamples& s) {
  s.estimate = EstimateSampleFromMsg(m);
}
inline void PutInto(const msg::ControlCommand& m, sim::StepSamples& s) {
  s.command = CommandSampleFromMsg(m);
}

// A step's outputs as the sample of a topic: false where the step has none for it (no sample
// in its slot; a command that is not finite, which is never published; a LandingStatus that is
// not due; a state without a touchdown).
bool FromStep(const sim::StepSamples& s, msg::VesselState& m);
bool FromStep(const sim::StepSamples& s, msg::QuadrotorState& m);
bool FromStep(const sim::StepSamples& s, msg::DisturbanceEstimate& m);
bool FromStep(const sim::StepSamples& s, msg::ControlCommand& m);
bool FromStep(const sim::StepSamples& s, msg::LandingStatus& m);
bool FromStep(const sim::StepSamples& s, msg::Touchdown& m);  // publish_system_ns now

}  // namespace shipland::dds
