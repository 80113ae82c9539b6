#include "shipland/vessels/live_vessel.hpp"

#include <fmt/format.h>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <cmath>
#include <thread>

#include "Ros2OdometryPubSubTypes.h"
#include "shipland/vessels/vessel_replay.hpp"

namespace shipland::vessels {

namespace fdds = eprosima::fastdds::dds;
using Odometry = nav_msgs::msg::dds_::Odometry_;

struct LiveVessel::Impl final : fdds::DataReaderListener {
  LiveVessel* owner = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* reader = nullptr;

  void on_data_available(fdds::DataReader* r) override {
    Odometry o;
    fdds::SampleInfo info;
    while (r->take_next_sample(&o, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      OdometryFields f;
      const auto& pose = o.pose().pose();
      const auto& twist = o.twist().twist();
      f.position[0] = pose.position().x();
      f.position[1] = pose.position().y();
      f.position[2] = pose.position().z();
      f.orientation[0] = pose.orientation().x();
      f.orientation[1] = pose.orientation().y();
      f.orientation[2] = pose.orientation().z();
      f.orientation[3] = pose.orientation().w();
      f.linear[0] = twist.linear().x();
      f.linear[1] = twist.linear().y();
      f.linear[2] = twist.linear().z();
      f.angular[0] = twist.angular().x();
      f.angular[1] = twist.angular().y();
      f.angular[2] = twist.angular().z();
      const std::int64_t stamp_ns =
          std::int64_t{o.header().stamp().sec()} * 1000000000 + o.header().stamp().nanosec();
      try {
        vessels::MotionSample m = MotionOfOdometry(f, owner->topic_);
        const std::string outside = vessels::OutsideEnvelope(m);
        if (!outside.empty()) throw vessels::StreamError(owner->topic_ + ": " + outside);
        owner->Take(m, stamp_ns);
      } catch (const vessels::StreamError& e) {
        ++owner->refused_;
        std::lock_guard<std::mutex> lock(owner->mutex_);
        owner->last_refusal_ = e.what();
      }
    }
  }
};

LiveVessel::LiveVessel(dds::Participant& p, const config::VesselSourceConfig& source)
    : topic_(source.topic),
      wire_topic_("rt" + source.topic),
      max_age_s_(source.max_age_s),
      impl_(std::make_unique<Impl>()) {
  impl_->owner = this;
  impl_->subscriber = p.subscriber();
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  impl_->reader = impl_->subscriber->create_datareader(
      p.GetTopic<nav_msgs::msg::dds_::Odometry_PubSubType>(wire_topic_), qos, impl_.get());
  if (impl_->reader == nullptr) throw dds::DdsError("cannot create a reader of " + wire_topic_);
}

LiveVessel::~LiveVessel() {
  if (impl_ && impl_->reader != nullptr) {
    impl_->reader->set_listener(nullptr);
    impl_->subscriber->delete_datareader(impl_->reader);
  }
}

void LiveVessel::Take(const vessels::MotionSample& in, std::int64_t stamp_ns) {
  vessels::MotionSample m = in;
  std::lock_guard<std::mutex> lock(mutex_);
  if (latest_) {
    // The heading across +-pi as one turn more; accelerations from the rates' change.
    turns_ += -2 * M_PI * std::round((m.psi2_rad - raw_heading_) / (2 * M_PI));
    const double dt = static_cast<double>(stamp_ns - latest_stamp_ns_) * 1e-9;
    if (dt > 0.0) {
      m.heave_acc_mps2 = (m.w2_mps - latest_->w2_mps) / dt;
      m.yaw_acc_radps2 = (m.r2_radps - latest_->r2_radps) / dt;
    } else {
      m.heave_acc_mps2 = latest_->heave_acc_mps2;
      m.yaw_acc_radps2 = latest_->yaw_acc_radps2;
    }
  }
  raw_heading_ = m.psi2_rad;
  m.psi2_rad += turns_;
  latest_ = m;
  latest_at_ = std::chrono::steady_clock::now();
  latest_stamp_ns_ = stamp_ns;
  ++received_;
}

bool LiveVessel::WaitForFirst(double timeout_s) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (received_.load() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return received_.load() > 0;
}

std::optional<sim::VesselSample> LiveVessel::At(double) const {
  vessels::MotionSample m;
  double age = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!latest_) return std::nullopt;
    m = *latest_;
    age = std::chrono::duration<double>(std::chrono::steady_clock::now() - latest_at_).count();
  }
  if (age > max_age_s_) return std::nullopt;
  // Carried forward to now by its rates.
  const double c = std::cos(m.psi2_rad), s = std::sin(m.psi2_rad);
  m.x2_m += (c * m.u2_mps - s * m.v2_mps) * age;
  m.y2_m += (s * m.u2_mps + c * m.v2_mps) * age;
  m.z2_m += m.w2_mps * age;
  m.psi2_rad += m.r2_radps * age;
  m.roll_rad += m.roll_rate_radps * age;
  m.pitch_rad += m.pitch_rate_radps * age;
  return VesselSampleOf(m);
}

std::string LiveVessel::Gap(double t_run_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!latest_) {
    return fmt::format("{} ({}): no nav_msgs/msg/Odometry has arrived (run time {} s)", topic_,
                       wire_topic_, t_run_s);
  }
  const double age =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - latest_at_).count();
  return fmt::format(
      "{} ({}): the newest nav_msgs/msg/Odometry is {:.3f} s old at run time {} s, more than "
      "vessel.source.max_age_s {} s: the ship's motion is lost",
      topic_, wire_topic_, age, t_run_s, max_age_s_);
}

std::string LiveVessel::last_refusal() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_refusal_;
}

}  // namespace shipland::vessels
