// The DDS glue: exact IDL <-> core conversions, a reliable stream across two participants with
// nothing lost, deadline counters from the listeners on the endpoints themselves, and clear
// errors for a bad QoS profile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/launch/process.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
using namespace std::chrono_literals;

namespace {
// Each test process on a domain of its own (CTest runs tests in parallel), claimed as a launch
// claims one and held until the process exits.
int TestDomain() {
  static const int domain = [] {
    int fd = -1;
    return shipland::launch::ClaimFreeDomain(&fd);
  }();
  return domain;
}

template <typename Pred>
bool WaitUntil(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}
}  // namespace

TEST(Conversions, RoundTripsAreExact) {
  core::VesselState v;
  v.x2_m = 1.25;
  v.z2_m = -0.3;
  v.psi2_rad = 2.0000001;
  v.u2_mps = 0.01;
  v.r2_radps = 1e-300;
  core::VesselKinematics k = core::KinematicsOf(v, core::VesselNominalAccel{0.123, -4.5});
  const msg::VesselState mv = shipland::dds::ToMsg(v, k);
  EXPECT_EQ(shipland::dds::VesselStateFromMsg(mv).Pack(), v.Pack());
  const core::VesselKinematics k2 = shipland::dds::VesselKinematicsFromMsg(mv);
  EXPECT_EQ(k2.heave_acc_mps2, 0.123);
  EXPECT_EQ(k2.yaw_acc_radps2, -4.5);
  EXPECT_EQ(k2.psi2_rad, v.psi2_rad);

  core::QuadrotorState q;
  q.p_E_m = core::Vec3(1, 2, 0.5);
  q.eta_rad = core::Vec3(-0.169, 0.169, 0.1);
  q.V_B_mps = core::Vec3(0.1, 0.2, 0.3);
  q.Omega_B_radps = core::Vec3(0.1, -0.1, 0.1);
  EXPECT_EQ(shipland::dds::QuadrotorStateFromMsg(shipland::dds::ToMsg(q)).Pack(), q.Pack());

  core::ControlOutput c;
  c.U0 = core::Vec4(12, -3, 1, 7);
  c.U = core::Vec4(10, -2, 1, 6);
  c.saturated_mask = 0b1011;
  core::QuadrotorInput in;
  in.F_total_N = 20.1;
  in.M_B_Nm = core::Vec3(-2.48, 1.24, 14.9);
  const msg::ControlCommand mc = shipland::dds::ToMsg(c, in);
  const core::ControlOutput c2 = shipland::dds::ControlOutputFromMsg(mc);
  EXPECT_EQ(c2.U0, c.U0);
  EXPECT_EQ(c2.U, c.U);
  EXPECT_EQ(c2.saturated_mask, c.saturated_mask);
  EXPECT_EQ(shipland::dds::QuadrotorInputFromMsg(mc).M_B_Nm, in.M_B_Nm);

  EXPECT_EQ(
      shipland::dds::DhatFromMsg(shipland::dds::ToMsg(core::Vec4(1, 2, 3, 4), core::Vec4::Zero())),
      core::Vec4(1, 2, 3, 4));
  core::QuadrotorDisturbanceTerms dq;
  dq.d_f_N = core::Vec3(0.1, 0.2, 0.3);
  EXPECT_EQ(shipland::dds::QuadrotorTruthFromMsg(shipland::dds::ToMsg(dq)).d_f_N, dq.d_f_N);
  core::VesselDisturbanceTerms dv;
  dv.d_t4 = 0.7;
  EXPECT_EQ(shipland::dds::VesselTruthFromMsg(shipland::dds::ToMsg(dv)).d_t4, 0.7);
}

TEST(Dds, ReliableStreamLosesNothingAndDeadlinesAreCounted) {
  shipland::dds::ForwardFastDdsLogToSpdlog();
  const std::string qos = shipland::dds::DefaultQosFile();
  shipland::dds::Participant ship(TestDomain(), qos, "shipland.participant");
  shipland::dds::Participant air(TestDomain(), qos, "shipland.participant");
  std::vector<std::uint64_t> seqs;
  std::mutex m;
  shipland::dds::Reader<msg::VesselStatePubSubType> reader(
      air, "shipland/test/vessel_state", "shipland.lockstep.step.reader",
      [&](const shipland::dds::Received<msg::VesselState>& r) {
        std::lock_guard<std::mutex> lock(m);
        seqs.push_back(r.sample.stamp().seq());
      });
  shipland::dds::Reader<msg::QuadrotorStatePubSubType> silent(air, "shipland/test/never",
                                                              "shipland.lockstep.step.reader");
  shipland::dds::Writer<msg::VesselStatePubSubType> writer(ship, "shipland/test/vessel_state",
                                                           "shipland.lockstep.step.writer");
  ASSERT_TRUE(WaitUntil([&] { return writer.counters().matched.load() > 0; }, 10s));

  const int n = 500;
  for (int k = 0; k < n; ++k) {
    core::VesselState v;
    v.z2_m = 0.001 * k;
    msg::VesselState s = shipland::dds::ToMsg(v, core::VesselKinematics{});
    shipland::dds::StampNow(s.stamp(), static_cast<std::uint64_t>(k), 0.001 * k);
    ASSERT_TRUE(writer.Publish(s));
  }
  ASSERT_TRUE(WaitUntil([&] { return reader.counters().received.load() >= n; }, 10s));
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_EQ(seqs.size(), static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) EXPECT_EQ(seqs[k], static_cast<std::uint64_t>(k));
  }
  const auto latest = reader.mailbox().Latest();
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->sample.stamp().seq(), static_cast<std::uint64_t>(n - 1));
  EXPECT_DOUBLE_EQ(latest->sample.z2_m(), 0.001 * (n - 1));
  EXPECT_GE(latest->receive_steady_ns, latest->sample.stamp().publish_steady_ns());

  // The writer stops: the 1 s deadline of the profile is missed on both ends, as the
  // listeners on the endpoints report it.
  EXPECT_TRUE(
      WaitUntil([&] { return reader.counters().requested_deadline_missed.load() > 0; }, 5s));
  EXPECT_TRUE(WaitUntil([&] { return writer.counters().offered_deadline_missed.load() > 0; }, 5s));
  EXPECT_EQ(reader.counters().samples_lost.load(), 0u);
  // A topic nobody writes is never heard: DDS raises no deadline event before a first sample.
  EXPECT_FALSE(silent.heard());
  EXPECT_EQ(silent.counters().requested_deadline_missed.load(), 0u);
}

TEST(Dds, BadProfilesAreRefusedByName) {
  const std::string qos = shipland::dds::DefaultQosFile();
  try {
    shipland::dds::Participant p(TestDomain(), qos, "no.such.participant");
    FAIL() << "accepted";
  } catch (const shipland::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("no.such.participant"), std::string::npos) << e.what();
  }
  shipland::dds::Participant p(TestDomain(), qos, "shipland.participant");
  try {
    shipland::dds::Writer<msg::VesselStatePubSubType> w(p, "shipland/test/x", "no.such.writer");
    FAIL() << "accepted";
  } catch (const shipland::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("no.such.writer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(shipland::dds::LoadQosProfiles("/nonexistent/qos.xml"), shipland::dds::DdsError);
}

// The latency histograms of ComponentStatus: buckets as the IDL documents them, quantiles
// within one bucket of the exact ones, the exact max, and a period restarting at each drain.
TEST(LatencyHistogram, BucketsQuantilesAndDrain) {
  using shipland::dds::LatencyBucketOf;
  using shipland::dds::LatencyBucketUpperUs;
  EXPECT_EQ(LatencyBucketOf(-5.0), 0);
  EXPECT_EQ(LatencyBucketOf(0.99), 0);
  EXPECT_EQ(LatencyBucketOf(1.0), 1);
  EXPECT_EQ(LatencyBucketOf(1.25), 1);
  EXPECT_EQ(LatencyBucketOf(10.0), 11);
  EXPECT_EQ(LatencyBucketOf(1e7), shipland::dds::kLatencyBuckets - 1);
  for (int i = 1; i < shipland::dds::kLatencyBuckets - 1; ++i) {
    EXPECT_EQ(LatencyBucketOf(0.999 * LatencyBucketUpperUs(i)), i) << i;
    EXPECT_EQ(LatencyBucketOf(1.001 * LatencyBucketUpperUs(i - 1)), i) << i;
  }

  shipland::dds::LatencyHistogram h;
  std::vector<double> us;
  for (int i = 0; i < 1000; ++i) us.push_back(50.0 + 0.45 * i);  // 50 .. 499.55 us
  us.push_back(12345.0);
  for (double v : us) h.Record(static_cast<std::int64_t>(v * 1e3), false);
  const auto w = h.Drain();
  EXPECT_EQ(w.total, us.size());
  EXPECT_DOUBLE_EQ(w.max_us, 12345.0);
  EXPECT_FALSE(w.cross_host);
  std::sort(us.begin(), us.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const double exact = us[static_cast<std::size_t>(q * (us.size() - 1))];
    const double est = shipland::dds::LatencyQuantileUs(w.counts, q, w.max_us);
    EXPECT_NEAR(est / exact, 1.0, 0.26) << "q " << q << ": " << est << " vs " << exact;
  }
  EXPECT_DOUBLE_EQ(shipland::dds::LatencyQuantileUs(w.counts, 1.0, w.max_us), 12345.0);

  h.Record(2000, true);  // 2 us, from another host
  const auto w2 = h.Drain();
  EXPECT_EQ(w2.total, us.size() + 1);
  EXPECT_TRUE(w2.cross_host);
  EXPECT_DOUBLE_EQ(w2.max_us, 2.0);
  std::uint64_t n = 0;
  for (auto c : w2.counts) n += c;
  EXPECT_EQ(n, 1u);
  const auto w3 = h.Drain();
  EXPECT_DOUBLE_EQ(w3.max_us, 0.0);
  EXPECT_FALSE(w3.cross_host);
  EXPECT_DOUBLE_EQ(shipland::dds::LatencyQuantileUs(w3.counts, 0.5, w3.max_us), 0.0);
}
