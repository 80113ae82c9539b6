// IDL samples <-> core types, in one place. Every conversion is exact (doubles copied).
#pragma once

#include "ShiplandTypes.h"
#include "shipland/core/controller.hpp"
#include "shipland/core/disturbances.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/relative_model.hpp"
#include "shipland/core/vessel.hpp"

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

msg::VesselTruth ToMsg(const core::VesselDisturbanceTerms& d);
core::VesselDisturbanceTerms VesselTruthFromMsg(const msg::VesselTruth& m);
msg::QuadrotorTruth ToMsg(const core::QuadrotorDisturbanceTerms& d);
core::QuadrotorDisturbanceTerms QuadrotorTruthFromMsg(const msg::QuadrotorTruth& m);

}  // namespace shipland::dds
