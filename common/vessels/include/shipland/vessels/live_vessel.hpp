// The ship's motion live from a ROS 2 topic (vessel.source kind ros2_topic): nav_msgs/msg/Odometry
// as rmw_fastrtps publishes it (topic /ship/odom as rt/ship/odom, type
// nav_msgs::msg::dds_::Odometry_), mapped as a bag's is (MotionOfOdometry), the heading unwrapped
// across +-pi and the heave and yaw accelerations from successive rates. At a run time it gives
// the newest sample carried forward to now by its rates (position by velocity, heading and deck
// attitude by their rates), and nothing once that sample is older than max_age_s.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/vessels/motion_stream.hpp"

namespace shipland::vessels {

class LiveVessel final : public sim::VesselStream {
 public:
  // Subscribes on p (best effort: it matches reliable and best-effort ROS 2 publishers).
  LiveVessel(dds::Participant& p, const config::VesselSourceConfig& source);
  ~LiveVessel() override;
  LiveVessel(const LiveVessel&) = delete;
  LiveVessel& operator=(const LiveVessel&) = delete;

  // Waits for the first valid sample; false after timeout_s without one.
  bool WaitForFirst(double timeout_s) const;
  std::optional<sim::VesselSample> At(double t_run_s) const override;
  std::string Gap(double t_run_s) const override;
  std::string Describe() const override { return "a live ROS 2 topic"; }

  const std::string& wire_topic() const { return wire_topic_; }
  std::uint64_t received() const { return received_.load(); }
  std::uint64_t refused() const { return refused_.load(); }  // did not decode as motion
  std::string last_refusal() const;

  struct Impl;  // the DDS reader and its listener (live_vessel.cpp)

 private:
  void Take(const vessels::MotionSample& m, std::int64_t stamp_ns);
  friend struct Impl;

  std::string topic_, wire_topic_;
  double max_age_s_;
  mutable std::mutex mutex_;
  std::optional<vessels::MotionSample> latest_;  // under mutex_
  std::chrono::steady_clock::time_point latest_at_;
  std::int64_t latest_stamp_ns_ = 0;
  double raw_heading_ = 0.0, turns_ = 0.0;
  std::string last_refusal_;
  std::atomic<std::uint64_t> received_{0}, refused_{0};
  std::unique_ptr<Impl> impl_;
};

}  // namespace shipland::vessels
