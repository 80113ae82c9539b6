// Deployment manifests: the shipped ones load as documented; each class of bad manifest is
// refused with a message naming the file, the line, the key, the value and what is allowed.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "shipland/config/deployment.hpp"
#include "text_fixture.hpp"

using namespace shipland::config;

namespace {
const std::string kShipAir = std::string(SHIPLAND_SOURCE_DIR) + "/deploy/ship-air.yaml";

std::string ShipAirText() {
  return shipland::testing::ReadText(kShipAir);
}

std::string With(const std::string& from, const std::string& to) {
  return shipland::testing::Replaced(ShipAirText(), from, to);
}

std::string ErrorOf(const std::string& text) {
  return shipland::testing::RefusalOf([&] { LoadDeploymentText(text, "bad.yaml"); });
}

void ExpectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}
}  // namespace

TEST(Deployment, ShipAirPlacesTheVesselOnShipAndTheRestOnAir) {
  const Deployment d = LoadDeploymentFile(kShipAir);
  ASSERT_EQ(d.hosts.size(), 2u);
  EXPECT_EQ(d.domain, 42);
  EXPECT_TRUE(d.clocks_synchronised);
  EXPECT_EQ(d.On("ship"), std::vector<std::string>{"vessel_motion"});
  EXPECT_EQ(d.On("air"), (std::vector<std::string>{"quadrotor_plant", "disturbance_observer",
                                                   "landing_controller", "recorder"}));
  const HostConfig* air = d.FindHost("air");
  ASSERT_NE(air, nullptr);
  EXPECT_EQ(air->address, "10.77.0.2");
  EXPECT_EQ(air->transport, Transport::kUdp);
  EXPECT_EQ(air->discovery.kind, DiscoveryConfig::Kind::kMulticast);
  EXPECT_EQ(air->log_dir, "logs");
}

TEST(Deployment, LocalRunsEverythingOnOneHost) {
  const Deployment d = LoadDeploymentFile(std::string(SHIPLAND_SOURCE_DIR) + "/deploy/local.yaml");
  ASSERT_EQ(d.hosts.size(), 1u);
  EXPECT_EQ(d.On("local").size(), 5u);
  EXPECT_EQ(d.hosts[0].transport, Transport::kUdp);
  EXPECT_EQ(LocalDeployment().On("local"), d.On("local"));
}

TEST(Deployment, PerHostOverridesReplaceTheDefaults) {
  const Deployment d = LoadDeploymentText(
      With("  air:\n    address: 10.77.0.2\n",
           "  air:\n    address: 10.77.0.2\n    transport: shm+udp\n    log_dir: /var/log/sl\n"
           "    discovery: {kind: server, server_host: ship, server_port: 12000}\n"),
      "m.yaml");
  const HostConfig* air = d.FindHost("air");
  EXPECT_EQ(air->transport, Transport::kShmUdp);
  EXPECT_EQ(air->log_dir, "/var/log/sl");
  EXPECT_EQ(air->discovery.kind, DiscoveryConfig::Kind::kServer);
  EXPECT_EQ(air->discovery.server_port, 12000);
  EXPECT_EQ(d.FindHost("ship")->transport, Transport::kUdp);  // the default stays
}

TEST(Deployment, AHostWithNothingUnderItKeepsTheDefaults) {
  const Deployment d =
      LoadDeploymentText(With("  ship:\n    address: 10.77.0.1\n", "  ship:\n"), "m.yaml");
  const HostConfig* ship = d.FindHost("ship");
  ASSERT_NE(ship, nullptr);
  EXPECT_TRUE(ship->address.empty());
  EXPECT_EQ(ship->transport, Transport::kUdp);
}

TEST(Deployment, TheRecorderDefaultsToTheControllersHost) {
  const Deployment d = LoadDeploymentText(With("  recorder: air\n", ""), "m.yaml");
  EXPECT_EQ(d.placement.at("recorder"), "air");
}

TEST(Deployment, AComponentAssignedTwiceIsRefused) {
  const std::string e =
      ErrorOf(With("  recorder: air\n", "  recorder: air\n  vessel_motion: air\n"));
  ExpectContains(e, "bad.yaml:");
  ExpectContains(e, "components.vessel_motion: given twice (first at line");
  ExpectContains(e, "as 'ship', here as 'air'); each key may appear once");
}

TEST(Deployment, AComponentNotAssignedIsRefused) {
  ExpectContains(ErrorOf(With("  disturbance_observer: air\n", "")),
                 "components.disturbance_observer: not assigned to any host");
}

TEST(Deployment, AnUnknownHostIsRefused) {
  const std::string e = ErrorOf(With("  quadrotor_plant: air\n", "  quadrotor_plant: boat\n"));
  ExpectContains(
      e, "components.quadrotor_plant: 'boat' is not a host of this manifest; hosts: ship, air");
}

TEST(Deployment, AnUnknownComponentIsRefused) {
  ExpectContains(ErrorOf(With("  recorder: air\n", "  recorder: air\n  gimbal: air\n")),
                 "components.gimbal: unknown component; allowed: vessel_motion");
}

TEST(Deployment, AMalformedAddressIsRefused) {
  const std::string e = ErrorOf(With("10.77.0.2", "10.77.0.300"));
  ExpectContains(e, "hosts.air.address: '10.77.0.300' is not allowed: must be an IPv4 address");
  ExpectContains(ErrorOf(With("10.77.0.2", "air.local")), "'air.local' is not allowed");
}

TEST(Deployment, BadValuesAreRefusedWithWhatIsAllowed) {
  ExpectContains(ErrorOf(With("transport: udp", "transport: tcp")),
                 "transport: 'tcp' is not allowed: must be one of shm+udp, udp");
  ExpectContains(ErrorOf(With("kind: multicast", "kind: broadcast")),
                 "discovery.kind: 'broadcast' is not allowed: must be one of multicast, server");
  ExpectContains(ErrorOf(With("domain: 42", "domain: 300")), "domain: 300 is not allowed");
  ExpectContains(ErrorOf(With("clocks: synchronised", "clocks: yes")),
                 "clocks: 'yes' is not allowed: must be one of synchronised, unsynchronised");
  ExpectContains(
      ErrorOf(With("    address: 10.77.0.1\n", "    address: 10.77.0.1\n    adress: x\n")),
      "hosts.ship.adress: unknown key");
}

TEST(Deployment, ADiscoveryServerOnAnUnknownOrAddresslessHostIsRefused) {
  using shipland::testing::Replaced;
  const std::string server = With("kind: multicast", "kind: server");
  ExpectContains(ErrorOf(Replaced(server, "server_host: ship", "server_host: dock")),
                 "discovery.server_host: 'dock' is not a host of this manifest");
  ExpectContains(ErrorOf(Replaced(server, "address: 10.77.0.1", "interface: eth0")),
                 "hosts.ship: the discovery server's host needs an address:");
}

TEST(Deployment, MissingFileAndBadYamlNameTheFile) {
  try {
    LoadDeploymentFile("/nonexistent/m.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    ExpectContains(e.what(), "/nonexistent/m.yaml: cannot open the deployment manifest");
  }
  ExpectContains(ErrorOf("hosts: [a\n"), "bad.yaml:");
}
