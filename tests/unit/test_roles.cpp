// The roles and the declared topology: the roles composed the way the component processes
// compose them (each air-side role computing the relative model from its own inputs, through
// the samples of its topics) equal the simulator bit for bit; the topology is consistent.
#include <gtest/gtest.h>

#include <set>

#include <cmath>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/simulator.hpp"
#include "shipland/sim/topology.hpp"

namespace sim = shipland::sim;
namespace core = shipland::core;
namespace topo = shipland::sim::topology;

namespace {

sim::Scenario Short() {
  sim::Scenario s;  // the paper's numbers are the structs' defaults
  s.quadrotor_initial.p_E_m.z() = 2.5;
  s.quadrotor_initial.eta_rad = core::Vec3(-0.17, 0.17, 0.3);
  s.sim.horizon_s = 2.0;
  return s;
}

TEST(Roles, ComposedAsTheProcessesDoEqualTheSimulatorBitForBit) {
  const sim::Scenario s = Short();
  sim::Simulator simulator(s);
  sim::VesselMotionRole vessel(s);
  sim::QuadrotorPlantRole plant(s);
  sim::ObserverRole observer(s);
  const sim::ControllerRole controller(s);
  sim::CommandSample command;
  sim::EstimateSample e;
  for (std::int64_t k = 0; k <= simulator.control_steps(); ++k) {
    if (k > 0) {
      plant.Advance(k - 1, command.input, command.k);
      vessel.Advance(k - 1);
      simulator.Advance();
    }
    const sim::VesselSample v = *vessel.Output(k);
    const sim::QuadrotorSample q = plant.Output(k);
    const core::Vec4 U0_prev = k > 0 ? command.control.U0 : core::Vec4::Zero();
    // The controller completes the observer's prediction of step k with its own e2 of step k;
    // the observer then steps k with the command of step k.
    const core::Vec4 Dhat = controller.EstimateFor(q, v.kinematics, k > 0 ? &e : nullptr);
    command = controller.Step(q, v.kinematics, Dhat);
    e = observer.Step(q, v.kinematics, U0_prev, s.sim.control_dt_s, command.control.U0, k);
    ASSERT_TRUE(Dhat == e.Dhat) << "step " << k << ": the completed prediction is the estimate";
    const sim::StepRecord& r = simulator.record();
    ASSERT_EQ(r.k, k);
    ASSERT_EQ(q.command_k, k - 1);
    ASSERT_TRUE(r.quadrotor.Pack() == q.state.Pack()) << "step " << k;
    ASSERT_EQ(r.vessel.z2_m, v.state.z2_m) << "step " << k;
    ASSERT_TRUE(r.Dhat == e.Dhat) << "step " << k;
    ASSERT_TRUE(r.control.U == command.control.U) << "step " << k;
    ASSERT_TRUE(r.control.U0 == command.control.U0) << "step " << k;
    ASSERT_TRUE(r.rel.e1 == command.e1) << "step " << k;
    const core::Vec4 D =
        sim::TrueLumpedDisturbance(s, q.state.eta_rad, q.truth, v.truth, command.control, nullptr);
    ASSERT_TRUE(r.D == D) << "step " << k;
  }
}

// Each role holds its own parameters (sim/role_params.hpp): a simulator copied in the middle of
// a sea-state landing (the deck window fitted, the descent under way) goes on as the original
// does, bit for bit, and the original is untouched by the copy's steps.
TEST(Roles, ASimulatorCopiedMidRunGoesOnAsTheOriginalBitForBit) {
  sim::Scenario s = shipland::config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) +
                                                       "/configs/sea_state_4.yaml")
                        .scenario;
  s.sim.horizon_s = 70.0;
  sim::Simulator original(s);
  while (original.record().k < 61000) original.Advance();  // past the first fit at 60 s
  sim::Simulator copy = original;
  for (int n = 0; n < 3000; ++n) copy.Advance();
  ASSERT_EQ(original.record().k, 61000) << "the copy's steps are its own";
  for (int n = 0; n < 3000; ++n) original.Advance();
  EXPECT_EQ(copy.record().k, original.record().k);
  EXPECT_TRUE(copy.record().quadrotor.Pack() == original.record().quadrotor.Pack());
  EXPECT_TRUE(copy.record().control.U == original.record().control.U);
  EXPECT_EQ(copy.record().phase, original.record().phase);
  EXPECT_EQ(copy.record().forecast.heave_m, original.record().forecast.heave_m);
  EXPECT_TRUE(original.record().forecast.valid);
}

TEST(Roles, PlantTimeIsTheControlStepsPlantSubStep) {
  sim::Scenario s;
  s.sim.plant_dt_s = 0.0005;
  s.sim.control_dt_s = 0.002;
  EXPECT_EQ(sim::PlantTime(s, 3, 2), 14 * 0.0005);
  EXPECT_EQ(sim::StepTime(s, 3), 3 * 0.002);
}

class CountingStream : public sim::VesselStream {
 public:
  std::optional<sim::VesselSample> At(double t) const override {
    if (t > 0.0015) return std::nullopt;
    sim::VesselSample v;
    v.state.z2_m = t;
    return v;
  }
  std::string Gap(double t) const override { return "none at " + std::to_string(t); }
};

TEST(Roles, VesselFromAStreamIsStampedWithTheStepAndEndsWhereTheStreamDoes) {
  const sim::Scenario s;
  const CountingStream stream;
  sim::VesselMotionRole vessel(s, &stream);
  const auto v1 = vessel.Output(1);
  ASSERT_TRUE(v1);
  EXPECT_EQ(v1->k, 1);
  EXPECT_EQ(v1->state.z2_m, 0.001);
  vessel.Advance(1);  // nothing to integrate
  EXPECT_FALSE(vessel.Output(2));
}

TEST(Topology, ReaderCountsFollowTheDeclaredInputs) {
  EXPECT_EQ(topo::ReaderCount(topo::kControlCommand, topo::Mode::kLockstep, nullptr), 3);
  EXPECT_EQ(topo::ReaderCount(topo::kControlCommand, topo::Mode::kRealtime, nullptr), 2);
  EXPECT_EQ(topo::ReaderCount(topo::kQuadrotorState, topo::Mode::kRealtime, nullptr), 2);
  EXPECT_EQ(topo::ReaderCount(topo::kDisturbanceEstimate, topo::Mode::kLockstep, nullptr), 1);
  // The simulation truth rides on the states: not a topic of its own.
  EXPECT_THROW(topo::Topic(topo::kVesselTruth), std::invalid_argument);
  EXPECT_EQ(
      topo::FindInput(topo::kVesselMotion, topo::kControlCommand, topo::Mode::kRealtime, nullptr),
      nullptr);
  EXPECT_THROW(topo::Role("autopilot"), std::invalid_argument);
  EXPECT_THROW(topo::ReaderCount("shipland/none", topo::Mode::kLockstep, nullptr),
               std::invalid_argument);
}

TEST(Topology, EveryTopicHasARoleAsWriterAndEveryTriggeredRoleOneTrigger) {
  std::set<std::string> roles;
  for (const auto& r : topo::Roles()) roles.insert(r.name);
  for (const auto& t : topo::Topics()) EXPECT_TRUE(roles.count(t.writer)) << t.name;
  for (const auto& i : topo::Inputs()) {
    EXPECT_NO_THROW(topo::Topic(i.topic));
    EXPECT_TRUE(roles.count(i.reader)) << i.reader;
    EXPECT_NE(topo::Topic(i.topic).writer, std::string(i.reader)) << "a role reading itself";
    // 0 or 1, or a clock only (the vessel's lead on the loop).
    EXPECT_TRUE(i.lag == 0 || i.lag == 1 ||
                (i.lag == topo::kVesselLead && std::string(i.reader) == topo::kVesselMotion))
        << i.reader << " " << i.topic;
  }
  for (const auto& r : topo::Roles()) {
    int triggers = 0;
    for (const auto& i : topo::InputsOf(r.name, topo::Mode::kRealtime, nullptr))
      triggers += i.trigger();
    EXPECT_EQ(triggers, r.paced_in_realtime ? 0 : 1) << r.name;
    // Lockstep: each role's first step needs nothing from a later one (no deadlock at n = 0)
    // other than samples of step 0 from roles that come before it in the step order.
    for (const auto& i : topo::InputsOf(r.name, topo::Mode::kLockstep, nullptr)) {
      if (i.lag > 0) continue;
      const std::string writer = topo::Topic(i.topic).writer;
      const auto names = topo::StepOrder();
      const auto wi = std::find(names.begin(), names.end(), writer) - names.begin();
      const auto ri = std::find(names.begin(), names.end(), std::string(r.name)) - names.begin();
      EXPECT_LT(wi, ri) << r.name << " waits for " << i.topic << " of the same step";
    }
  }
}

TEST(Topology, ProcessTableHasARowPerRole) {
  const std::string t = topo::ProcessTableMarkdown();
  EXPECT_NE(t.find("| `vessel_motion` | `ControlCommand` (lockstep only, as its clock) | "
                   "`VesselState` |"),
            std::string::npos)
      << t;
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 4);
}

}  // namespace

namespace {

template <typename F>
std::string RefusalOf(F make) {
  try {
    make();
  } catch (const core::ParameterError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Parameters, CheckedWhereTheyAreUsed) {
  sim::Scenario s;
  s.quadrotor.mass_kg = -1.0;
  EXPECT_EQ(RefusalOf([&] { sim::QuadrotorPlantRole r(s); }),
            "QuadrotorParams.mass_kg: -1 is not allowed: must be finite and > 0");
  s = sim::Scenario{};
  s.quadrotor.inertia_kgm2[2] = std::nan("");
  EXPECT_EQ(RefusalOf([&] { core::QuadrotorModel m(s.quadrotor); }),
            "QuadrotorParams.inertia_kgm2[2]: nan is not allowed: must be finite and > 0");
  s = sim::Scenario{};
  s.controller.k2[1] = 0.0;
  EXPECT_EQ(RefusalOf([&] { sim::ControllerRole r(s); }),
            "ControllerParams.k2[1]: 0 is not allowed: must be finite and > 0");
  s = sim::Scenario{};
  s.controller.bounds.lower[0] = 11.0;
  EXPECT_EQ(RefusalOf([&] { core::BacksteppingController c(s.controller); }),
            "ControllerParams.bounds.lower[0]: 11 is not allowed: must be <= "
            "ControllerParams.bounds.upper[0] = 10");
  s = sim::Scenario{};
  s.observer.L[3] = -0.3;
  EXPECT_EQ(RefusalOf([&] { sim::ObserverRole r(s); }),
            "ObserverParams.L[3]: -0.29999999999999999 is not allowed: must be finite and > 0");
  s = sim::Scenario{};
  s.vessel.d33 = -60.0;
  EXPECT_EQ(RefusalOf([&] { sim::VesselMotionRole r(s); }),
            "VesselParams.d33: -60 is not allowed: must be finite and >= 0");
  s = sim::Scenario{};
  s.quadrotor_disturbance.noise_variance = -0.01;
  EXPECT_NE(RefusalOf([&] { sim::Simulator r(s); }).find("noise_variance"), std::string::npos);
  s = sim::Scenario{};
  s.sim.control_dt_s = 0.0;
  EXPECT_EQ(RefusalOf([&] { sim::ControllerRole r(s); }),
            "sim.control_dt_s: 0 is not allowed: must be finite and > 0");
  EXPECT_EQ(RefusalOf([&] { core::QuadrotorPlant p(s.quadrotor, s.quadrotor_disturbance, 0, 1); }),
            "QuadrotorPlant noise period: 0 plant steps is not allowed: must be >= 1");
  EXPECT_EQ(RefusalOf([] { sim::Simulator r(sim::Scenario{}); }), "(accepted)");
}

}  // namespace

// timing.status_rate_hz: the controller's status with the first command of each period, with
// every command whose flight mode or landing phase differs from the last status's, and with the
// last step's; without a rate, with every command. The deadline of LandingStatus follows the
// rate, that of every other topic the control period.
TEST(Roles, TheStatusIsDueAtItsRateAtEveryTransitionAndAtTheLastStep) {
  sim::Scenario s = Short();
  s.sim.horizon_s = 2.005;  // a last step that starts no period
  const std::int64_t last = s.ControlSteps();
  sim::ControllerRole every(s);
  sim::CommandSample out;
  for (std::int64_t k = 0; k <= 30; ++k) {
    out.k = k;
    out.t_s = static_cast<double>(k) * s.sim.control_dt_s;
    EXPECT_TRUE(every.StatusDue(out)) << k;
  }
  const double step_deadline = topo::DeadlineS(s, topo::kLandingStatus);
  s.status_rate_hz = 100.0;  // every 10 steps at 1 kHz
  sim::ControllerRole role(s);
  std::vector<std::int64_t> due;
  for (std::int64_t k = 0; k <= last; ++k) {
    out.k = k;
    out.t_s = static_cast<double>(k) * s.sim.control_dt_s;
    out.mode = k >= 15 && k < 33 ? sim::FlightMode::kNoEstimate : sim::FlightMode::kTracking;
    out.phase = k >= 47 ? sim::LandingPhase::kDescend : sim::LandingPhase::kHold;
    if (k == 62) continue;  // a state the controller passed over: the period still starts
    if (role.StatusDue(out)) due.push_back(k);
  }
  const std::vector<std::int64_t> head(due.begin(), due.begin() + 10);
  EXPECT_EQ(head, (std::vector<std::int64_t>{0, 10, 15, 20, 30, 33, 40, 47, 50, 60}));
  EXPECT_EQ(due[10], 70);  // the period of 60 had its status: 62 passed over, 63 is not due
  EXPECT_EQ(due[due.size() - 2], 2000);
  EXPECT_EQ(due.back(), last);
  EXPECT_EQ(due.size(), 201u + 3u + 1u);  // 201 periods, 3 transitions, the last step
  EXPECT_DOUBLE_EQ(topo::DeadlineS(s, topo::kLandingStatus),
                   std::max(step_deadline, sim::StepDeadlineS(s.failsafe, 0.01)));
  EXPECT_DOUBLE_EQ(topo::DeadlineS(s, topo::kControlCommand), step_deadline);
}
