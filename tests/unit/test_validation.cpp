// What every reader refuses (dds/validation.hpp), rule by rule, with the clock injected, and
// the loopback counting it; links the DDS glue and the scenario reader alone.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "failsafe_fixture.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/validation.hpp"
#include "text_fixture.hpp"

namespace {

using namespace shipland;
using namespace shipland::testing;
namespace sdds = shipland::dds;

msg::VesselState Vessel() {
  msg::VesselState v;
  v.z2_m(0.1);
  v.psi2_rad(2.0);
  return v;
}

// A received sample of step k from writer w, arrived at steady time now_ns.
template <typename Sample>
sdds::Received<Sample> At(Sample m, std::uint64_t k, std::int64_t now_ns, std::uint8_t w = 1) {
  sdds::StampNow(m.stamp(), k, static_cast<double>(k) * S().sim.control_dt_s);
  sdds::Received<Sample> r;
  r.sample = m;
  r.receive_steady_ns = now_ns;
  r.writer[15] = w;
  return r;
}

template <typename Sample>
std::optional<sdds::Refusal> Check(sdds::SampleGate<Sample>& gate, const sdds::Received<Sample>& r,
                                   std::string* field = nullptr) {
  return gate.Check(r, field);
}

TEST(Validation, NonFiniteAndOutOfEnvelopeFieldsAreRefusedNamingTheField) {
  sdds::StepGate<msg::VesselState> gate("VesselState", sdds::ValidationLimits::Of(S()),
                                        sdds::StepRule::kAny);
  const std::int64_t t = sdds::SteadyNowNs();
  std::string field;
  msg::VesselState v = Vessel();
  v.z2_m(kNaN);
  EXPECT_EQ(Check(gate, At(v, 0, t), &field), sdds::Refusal::kNotFinite);
  EXPECT_NE(field.find("z2_m = nan"), std::string::npos) << field;
  v.z2_m(1e308);
  EXPECT_EQ(Check(gate, At(v, 0, t), &field), sdds::Refusal::kOutOfEnvelope);
  EXPECT_NE(field.find("z2_m = 1e+308 (|z2_m| <= 30)"), std::string::npos) << field;
  v.z2_m(0.1);
  v.r2_radps(std::numeric_limits<double>::infinity());
  EXPECT_EQ(Check(gate, At(v, 0, t)), sdds::Refusal::kNotFinite);
  v.r2_radps(0.0);
  EXPECT_EQ(Check(gate, At(v, 0, t)), std::nullopt);  // a good one passes
}

TEST(Validation, CommandsBeyondTheSaturationBoundsAndStatesAheadOfTheirCommandAreRefused) {
  sdds::StepGate<msg::ControlCommand> commands("ControlCommand", sdds::ValidationLimits::Of(S()),
                                               sdds::StepRule::kAny);
  const std::int64_t t = sdds::SteadyNowNs();
  msg::ControlCommand c;
  c.U()[0] = 10.5;  // upper[0] is 10 in the paper
  c.F_total_N(20.0);
  std::string field;
  EXPECT_EQ(Check(commands, At(c, 0, t), &field), sdds::Refusal::kOutOfEnvelope);
  EXPECT_NE(field.find("U[0]"), std::string::npos) << field;
  c.U()[0] = 10.0;
  c.U0()[3] = 1e7;  // beyond max_abs_U0
  EXPECT_EQ(Check(commands, At(c, 0, t)), sdds::Refusal::kOutOfEnvelope);
  c.U0()[3] = 1e5;
  EXPECT_EQ(Check(commands, At(c, 0, t)), std::nullopt);

  sdds::StepGate<msg::QuadrotorState> states("QuadrotorState", sdds::ValidationLimits::Of(S()),
                                             sdds::StepRule::kAny);
  msg::QuadrotorState q;
  q.command_seq(5);  // held a command of step 5 before step 3: impossible
  EXPECT_EQ(Check(states, At(q, 3, t), &field), sdds::Refusal::kOutOfEnvelope);
  EXPECT_NE(field.find("command_seq"), std::string::npos);
  q.command_seq(sdds::kNoCommandSeq);
  EXPECT_EQ(Check(states, At(q, 3, t)), std::nullopt);
}

TEST(Validation, SeqRepeatsBackwardsPastTheHorizonAndStampTimeAreRefused) {
  sdds::StepGate<msg::VesselState> gate("VesselState", sdds::ValidationLimits::Of(S()),
                                        sdds::StepRule::kAny);
  const std::int64_t t = sdds::SteadyNowNs();
  EXPECT_EQ(Check(gate, At(Vessel(), 10, t)), std::nullopt);
  EXPECT_EQ(Check(gate, At(Vessel(), 10, t)), sdds::Refusal::kSeqRepeated);
  EXPECT_EQ(Check(gate, At(Vessel(), 9, t)), sdds::Refusal::kSeqBackwards);
  EXPECT_EQ(Check(gate, At(Vessel(), 12, t)), std::nullopt);  // a lost sample is no fault
  auto wrong_time = At(Vessel(), 13, t);
  wrong_time.sample.stamp().sim_time_s(0.5);
  EXPECT_EQ(Check(gate, wrong_time), sdds::Refusal::kTimeMismatch);
  // The forged command of the issue: seq 2^62, which no horizon reaches.
  auto forged = At(Vessel(), std::uint64_t{1} << 62, t);
  EXPECT_TRUE(Check(gate, forged).has_value());
  const std::int64_t last = S().ControlSteps();
  auto past = At(Vessel(), static_cast<std::uint64_t>(last + 1), t);
  std::string field;
  EXPECT_EQ(Check(gate, past, &field), sdds::Refusal::kSeqJump);
  EXPECT_NE(field.find("horizon"), std::string::npos) << field;
}

TEST(Validation, LockstepTakesEveryStepInOrderAndRealtimeNothingAheadOfItsClock) {
  const std::int64_t t = sdds::SteadyNowNs();
  sdds::StepGate<msg::VesselState> lockstep("VesselState", sdds::ValidationLimits::Of(S()),
                                            sdds::StepRule::kLockstep);
  EXPECT_EQ(Check(lockstep, At(Vessel(), 0, t)), std::nullopt);
  EXPECT_EQ(Check(lockstep, At(Vessel(), 1, t)), std::nullopt);
  EXPECT_EQ(Check(lockstep, At(Vessel(), 3, t)), sdds::Refusal::kSeqJump);

  sdds::StepGate<msg::VesselState> realtime("VesselState", sdds::ValidationLimits::Of(S()),
                                            sdds::StepRule::kRealtime);
  const std::int64_t created = sdds::SteadyNowNs();
  const std::int64_t lead = S().failsafe.envelope.seq_lead_steps;  // 50 steps of 1 ms
  // One second after the reader was created, step 1000 + lead is the furthest allowed.
  const std::int64_t one_s = created + 1'000'000'000;
  EXPECT_EQ(Check(realtime, At(Vessel(), static_cast<std::uint64_t>(1000 + lead - 5), one_s)),
            std::nullopt);
  EXPECT_EQ(Check(realtime, At(Vessel(), static_cast<std::uint64_t>(1000 + lead + 50), one_s)),
            sdds::Refusal::kSeqJump);
  // A consumer that fell behind may jump to the newest: no bound from the previous sample.
  EXPECT_EQ(Check(realtime, At(Vessel(), 1900, created + 2'000'000'000)), std::nullopt);
}

TEST(Validation, OneWriterPerTopicUntilItIsGone) {
  sdds::StepGate<msg::ControlCommand> gate("ControlCommand", sdds::ValidationLimits::Of(S()),
                                           sdds::StepRule::kAny);
  const std::int64_t t = sdds::SteadyNowNs();
  msg::ControlCommand c;
  EXPECT_EQ(Check(gate, At(c, 0, t, 1)), std::nullopt);
  std::string field;
  EXPECT_EQ(Check(gate, At(c, 1, t, 2), &field), sdds::Refusal::kForeignWriter);
  EXPECT_NE(field.find("locked onto"), std::string::npos) << field;
  EXPECT_EQ(Check(gate, At(c, 1, t, 1)), std::nullopt);
  sdds::WriterId first{};
  first[15] = 1;
  gate.WriterGone(first);
  EXPECT_EQ(Check(gate, At(c, 2, t, 2)), std::nullopt);  // the second takes over
  EXPECT_EQ(Check(gate, At(c, 3, t, 1)), sdds::Refusal::kForeignWriter);
}

TEST(Validation, TheLoopbackCountsRefusalsPerReasonAndDeliversNothingRefused) {
  sdds::LoopbackBus bus;
  auto reader = bus.MakeReader<msg::VesselState>(
      "v", nullptr, nullptr,
      std::make_unique<sdds::StepGate<msg::VesselState>>("v", sdds::ValidationLimits::Of(S()),
                                                         sdds::StepRule::kAny));
  auto writer = bus.MakeWriter<msg::VesselState>("v");
  auto forger = bus.MakeWriter<msg::VesselState>("v");
  msg::VesselState v = Vessel();
  sdds::StampNow(v.stamp(), 0, 0.0);
  writer->Publish(v);
  v.z2_m(kNaN);
  sdds::StampNow(v.stamp(), 1, 0.001);
  writer->Publish(v);
  v.z2_m(0.3);
  forger->Publish(v);
  EXPECT_EQ(reader->counters().received.load(), 1u);
  EXPECT_EQ(reader->counters().refused[static_cast<int>(sdds::Refusal::kNotFinite)].load(), 1u);
  EXPECT_EQ(reader->counters().refused[static_cast<int>(sdds::Refusal::kForeignWriter)].load(), 1u);
  EXPECT_EQ(reader->mailbox().Latest()->sample.z2_m(), 0.1);
  EXPECT_NE(reader->counters().LastRefusal().find("foreign_writer"), std::string::npos);
}

}  // namespace

// The landing window's deck forecast in LandingStatus: a nan or an absurd value is refused,
// naming the field, as every other field is.
TEST(Validation, AForgedDeckForecastInLandingStatusIsRefused) {
  sdds::StepGate<msg::LandingStatus> gate("LandingStatus", sdds::ValidationLimits::Of(S()),
                                          sdds::StepRule::kAny);
  const std::int64_t t = sdds::SteadyNowNs();
  std::string field;
  msg::LandingStatus m;
  m.forecast_valid(true);
  m.forecast_horizon_s(2.5);
  m.forecast_deck_pitch_rad(0.01);
  EXPECT_EQ(Check(gate, At(m, 0, t)), std::nullopt);  // a good one passes
  m.forecast_deck_pitch_rad(kNaN);
  EXPECT_EQ(Check(gate, At(m, 0, t), &field), sdds::Refusal::kNotFinite);
  EXPECT_NE(field.find("forecast_deck_pitch_rad"), std::string::npos) << field;
  m.forecast_deck_pitch_rad(0.01);
  m.forecast_horizon_s(-1.0);
  EXPECT_NE(Check(gate, At(m, 0, t), &field), std::nullopt);
  EXPECT_NE(field.find("forecast_horizon_s"), std::string::npos) << field;
}
