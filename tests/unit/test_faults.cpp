// The topic faults a writer applies (components/faults.hpp) on the samples of their scheduled
// times.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "failsafe_fixture.hpp"
#include "shipland/components/faults.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/loopback.hpp"
#include "text_fixture.hpp"

namespace {

using namespace shipland;
using namespace shipland::testing;
namespace sdds = shipland::dds;

TEST(Faults, AWriterDropsDelaysAndCorruptsTheSamplesOfTheScheduledTimes) {
  sdds::LoopbackBus bus;
  auto reader = bus.MakeReader<msg::VesselState>("v", nullptr, nullptr);
  std::vector<config::FaultSpec> faults(3);
  faults[0].kind = config::FaultSpec::Kind::kDrop;
  faults[0].at_s = 0.002;
  faults[0].duration_s = 0.002;  // steps 2, 3
  faults[1].kind = config::FaultSpec::Kind::kCorrupt;
  faults[1].at_s = 0.005;
  faults[1].duration_s = 0.001;  // step 5
  faults[1].field = "z2_m";
  faults[2].kind = config::FaultSpec::Kind::kDelay;
  faults[2].at_s = 0.007;
  faults[2].duration_s = 0.001;  // step 7, until step 9
  faults[2].delay_s = 0.002;
  components::FaultyWriter<msg::VesselState> w(bus.MakeWriter<msg::VesselState>("v"), faults);
  std::vector<std::pair<std::uint64_t, double>> got;
  for (std::uint64_t k = 0; k < 11; ++k) {
    msg::VesselState v;
    v.z2_m(0.1);
    v.psi2_rad(2.0);
    sdds::StampNow(v.stamp(), k, 0.001 * static_cast<double>(k));
    w.Publish(v);
    const auto l = reader->mailbox().Latest();
    if (l && (got.empty() || got.back().first != l->sample.stamp().seq())) {
      got.emplace_back(l->sample.stamp().seq(), l->sample.z2_m());
    }
  }
  std::vector<std::uint64_t> seqs;
  for (const auto& [k, z] : got) seqs.push_back(k);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{0, 1, 4, 5, 6, 8, 9, 10}));  // 7 behind 8
  EXPECT_TRUE(std::isnan(got[3].second));
  EXPECT_EQ(reader->counters().received.load(), 9u);  // 7 arrived late, kept by no mailbox
  config::FaultSpec no_such_field;
  no_such_field.kind = config::FaultSpec::Kind::kCorrupt;
  no_such_field.duration_s = 1.0;
  no_such_field.field = "nope";
  EXPECT_THROW(components::FaultyWriter<msg::VesselState>(bus.MakeWriter<msg::VesselState>("v"),
                                                          {no_such_field}),
               config::ConfigError);
}

}  // namespace
