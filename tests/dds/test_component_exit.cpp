// Every component's binding, on real DDS, returning early (its peers never come, so Start gives
// up) while a writer keeps publishing every input it reads: the component and its readers are
// destroyed under a middleware thread that is still delivering. Built with the sanitizers in
// CI, where a listener reaching a destroyed object is reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "../unit/text_fixture.hpp"
#include "ShiplandTypesPubSubTypes.h"
#include "shipland/components/bindings.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/launch/process.hpp"

namespace components = shipland::components;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace topo = shipland::sim::topology;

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

std::string ShortPaper() {
  return shipland::testing::PaperWithHorizon("0.5",
                                             "shipland_exit_" + std::to_string(getpid()) + ".yaml");
}

// Publishes samples of one topic as fast as it can until stopped.
template <typename PubSubType>
class Flood {
 public:
  Flood(sdds::Participant& p, const char* topic, const std::string& mode)
      // Realtime: the components' deadline (sim::StepDeadlineS of the paper's 1 kHz), or the
      // writer would not match them. The steps of the horizon over and over: each reader
      // takes every one through its gate (and refuses most).
      : writer_(p, topic,
                shipland::dds::topics::StepProfile(shipland::dds::topics::StepEndpoint::kWriter,
                                                   *shipland::sim::TimingModeFromString(mode)),
                mode == "realtime" ? 0.05 : 0.0),
        thread_([this] {
          typename PubSubType::type m;
          for (std::uint64_t n = 0; !stop_.load(); ++n) {
            const std::uint64_t k = n % 100;
            sdds::StampNow(m.stamp(), k, 0.001 * static_cast<double>(k));
            writer_.Publish(m);
            if (k % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
          }
        }) {}
  ~Flood() {
    stop_.store(true);
    thread_.join();
  }

 private:
  sdds::Writer<PubSubType> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class EarlyExit : public ::testing::TestWithParam<std::string> {};

TEST_P(EarlyExit, TheBindingReturnsAndTheComponentGoesWhileItsInputsFlow) {
  sdds::FastDdsLogGuard log_guard;
  const std::string mode = GetParam();
  components::Options o;
  o.config = ShortPaper();
  o.domain = TestDomain();
  o.mode = mode;
  o.startup_timeout_s = 0.5;
  sdds::Participant peer(o.domain, sdds::DefaultQosFile(),
                         shipland::dds::topics::kParticipantProfile);
  Flood<msg::QuadrotorStatePubSubType> quad(peer, topo::kQuadrotorState, mode);
  Flood<msg::VesselStatePubSubType> vessel(peer, topo::kVesselState, mode);
  Flood<msg::ControlCommandPubSubType> command(peer, topo::kControlCommand, mode);
  Flood<msg::DisturbanceEstimatePubSubType> estimate(peer, topo::kDisturbanceEstimate, mode);
  const components::ReplayOverrides none;
  for (const auto& role : topo::RoleNames()) {
    auto c = std::make_unique<components::Component>(role, o);
    int rc = -1;
    if (role == topo::kVesselMotion) rc = components::BindVesselMotion(*c, none);
    if (role == topo::kQuadrotorPlant) rc = components::BindQuadrotorPlant(*c);
    if (role == topo::kDisturbanceObserver) rc = components::BindDisturbanceObserver(*c);
    if (role == topo::kLandingController) rc = components::BindLandingController(*c);
    EXPECT_EQ(rc, 1) << role << " did not give up on its missing peers";
    c.reset();  // while the floods go on
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, EarlyExit, ::testing::Values("lockstep", "realtime"));

}  // namespace
