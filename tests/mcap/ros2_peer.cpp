// shipland_ros2_peer: a DDS peer that behaves as ROS 2 over rmw_fastrtps does, for the tests of
// shipland's ROS 2 interop (no ROS 2 installation needed).
//   odom DOMAIN SECONDS RATE_HZ [bad]
//                                 publishes nav_msgs/msg/Odometry on /ship/odom (rt/ship/odom,
//                                 nav_msgs::msg::dds_::Odometry_): a ship heaving 0.4 sin(t) m,
//                                 heading 0.7 rad, 3 m/s ahead; one line per second. bad: every
//                                 orientation a zero quaternion (no rotation at all)
//   listen DOMAIN SECONDS         prints every writer discovered ("writer TOPIC TYPE"), reads
//                                 /shipland/vessel_state as a ROS 2 node would (rt/shipland/
//                                 vessel_state, shipland_msgs::msg::dds_::VesselState_) and
//                                 prints each second how many samples came and the last heave
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "Ros2OdometryPubSubTypes.h"
#include "ShiplandTypesPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

struct Discovery final : fdds::DomainParticipantListener {
  std::mutex mutex;
  std::set<std::string> seen;
  std::atomic<long> samples{0};
  std::atomic<double> last_z2{0.0};
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const std::string line =
        "writer " + info.info.topicName().to_string() + " " + info.info.typeName().to_string();
    std::lock_guard<std::mutex> lock(mutex);
    if (seen.insert(line).second) std::printf("%s\n", line.c_str()), std::fflush(stdout);
  }
  void on_data_available(fdds::DataReader* r) override {
    shipland::msg::VesselState v;
    fdds::SampleInfo info;
    while (r->take_next_sample(&v, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++samples;
      last_z2 = v.z2_m();
    }
  }
};

int Odom(fdds::DomainParticipant* p, double seconds, double rate, bool bad) {
  fdds::TypeSupport type(new nav_msgs::msg::dds_::Odometry_PubSubType());
  type.register_type(p);
  auto* topic = p->create_topic("rt/ship/odom", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;  // ROS 2's default: reliable
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.history().depth = 10;
  auto* w = pub->create_datawriter(topic, qos);
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  long n = 0;
  for (auto next = start;
       std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds);
       next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period)) {
    std::this_thread::sleep_until(next);
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nav_msgs::msg::dds_::Odometry_ o;
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    const long long ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
    o.header().stamp().sec(static_cast<int>(ns / 1000000000));
    o.header().stamp().nanosec(static_cast<unsigned>(ns % 1000000000));
    o.header().frame_id("odom");
    o.child_frame_id("base_link");
    const double psi = 0.7;
    o.pose().pose().position().x(3.0 * std::cos(psi) * t);
    o.pose().pose().position().y(3.0 * std::sin(psi) * t);
    o.pose().pose().position().z(0.4 * std::sin(t));
    o.pose().pose().orientation().z(bad ? 0.0 : std::sin(psi / 2));
    o.pose().pose().orientation().w(bad ? 0.0 : std::cos(psi / 2));
    o.twist().twist().linear().x(3.0);
    o.twist().twist().linear().z(0.4 * std::cos(t));
    w->write(&o);
    if (++n % static_cast<long>(rate) == 0) std::printf("published %ld\n", n), std::fflush(stdout);
  }
  std::printf("published %ld in all\n", n);
  return 0;
}

int Listen(fdds::DomainParticipant* p, Discovery& d, double seconds) {
  // The type under the name rmw_fastrtps gives shipland_msgs/msg/VesselState.
  auto* support = new shipland::msg::VesselStatePubSubType();
  support->setName("shipland_msgs::msg::dds_::VesselState_");
  fdds::TypeSupport type(support);
  type.register_type(p);
  auto* topic =
      p->create_topic("rt/shipland/vessel_state", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  auto* r = sub->create_datareader(topic, qos, &d);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {  // a line a second: it may be killed
    std::this_thread::sleep_for(std::chrono::seconds(1));
    std::printf("vessel_state samples %ld last z2 %.6f\n", d.samples.load(), d.last_z2.load());
    std::fflush(stdout);
  }
  r->set_listener(nullptr);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: shipland_ros2_peer odom DOMAIN SECONDS RATE | listen DOMAIN SECONDS\n");
    return 2;
  }
  const std::string mode = argv[1];
  const int domain = std::stoi(argv[2]);
  const double seconds = std::stod(argv[3]);
  Discovery d;
  auto* p = fdds::DomainParticipantFactory::get_instance()->create_participant(
      domain, fdds::PARTICIPANT_QOS_DEFAULT, &d, fdds::StatusMask::none());
  if (p == nullptr) return 1;
  int rc = 2;
  if (mode == "odom" && (argc == 5 || argc == 6)) {
    rc = Odom(p, seconds, std::stod(argv[4]), argc == 6 && std::string(argv[5]) == "bad");
  }
  if (mode == "listen") rc = Listen(p, d, seconds);
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return rc;
}
