// The two sides of shipland_pingpong's hop (pingpong.cpp): shipland's own endpoints, and bare
// Fast DDS with three ways of waiting (a listener's hand-off, a WaitSet, answering on the
// listener's thread).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"

namespace pingpong {

namespace fdds = eprosima::fastdds::dds;
namespace sdds = shipland::dds;
namespace msg = shipland::msg;
namespace topics = shipland::dds::topics;
using eprosima::fastrtps::types::ReturnCode_t;

inline constexpr std::uint64_t kStopSeq = ~std::uint64_t{0};  // ping tells pong to end

struct Options {
  std::string role, impl, qos, out, security_dir, security_mode = "encrypt";
  int domain = 0;
  int count = 5000;
  int warmup = 500;
  double timeout_s = 20.0;
};

// One side of the hop: write a sample, wait for a sample with a given seq.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  virtual bool Matched() = 0;
  virtual void Write(std::uint64_t seq) = 0;
  // Waits for seq on the input (kStopSeq matches any: the pong waits for whatever comes).
  // Returns the seq received, or nothing on timeout.
  virtual std::optional<std::uint64_t> Wait(std::uint64_t seq, std::chrono::nanoseconds t) = 0;
  // The name of the writer's data-sharing segment in /dev/shm, if it has one.
  virtual std::string DataSharingSegment() = 0;
};

inline std::string SegmentName(const fdds::DataWriter* w) {
  std::ostringstream o;
  o << "fast_datasharing_" << w->guid().guidPrefix << "_" << w->guid().entityId;
  return o.str();
}

class ShiplandEndpoint : public Endpoint {
 public:
  ShiplandEndpoint(const Options& o, const char* out_topic, const char* in_topic)
      : participant_(o.domain, o.qos, topics::kParticipantProfile),
        writer_(participant_, out_topic,
                topics::StepProfile(topics::StepEndpoint::kWriter,
                                    shipland::sim::TimingMode::kRealtime)),
        reader_(participant_, in_topic,
                topics::StepProfile(topics::StepEndpoint::kReader,
                                    shipland::sim::TimingMode::kRealtime),
                nullptr, &signal_) {}
  bool Matched() override {
    return writer_.counters().matched.load() > 0 && reader_.counters().matched.load() > 0;
  }
  void Write(std::uint64_t seq) override {
    sdds::StampNow(sample_.stamp(), seq, 0.0);
    writer_.Publish(sample_);
  }
  std::optional<std::uint64_t> Wait(std::uint64_t seq, std::chrono::nanoseconds t) override {
    std::optional<std::uint64_t> got;
    signal_.WaitFor(
        [&] {
          const std::uint64_t v = reader_.mailbox().version();
          if (v == seen_version_) return false;
          seen_version_ = v;
          const auto latest = reader_.mailbox().Latest();
          if (!latest) return false;
          const std::uint64_t s = latest->sample.stamp().seq();
          if (seq != kStopSeq && s != seq) return false;
          got = s;
          return true;
        },
        t);
    return got;
  }
  std::string DataSharingSegment() override { return SegmentName(writer_.get()); }

 private:
  sdds::Participant participant_;
  sdds::Signal signal_;
  sdds::Writer<msg::QuadrotorStatePubSubType> writer_;
  sdds::Reader<msg::QuadrotorStatePubSubType> reader_;
  msg::QuadrotorState sample_;
  std::uint64_t seen_version_ = 0;
};

class BareEndpoint : public Endpoint, public fdds::DataReaderListener {
 public:
  // How the sample reaches the waiting thread (--impl): the listener wakes it, the thread waits
  // in a WaitSet, or (the pong) the listener answers itself.
  enum class Waiting { kListenerWakes, kWaitSet, kAnswerInListener };
  BareEndpoint(const Options& o, const char* out_topic, const char* in_topic, Waiting wait)
      : wait_(wait) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(o.qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error(o.qos + ": cannot load the XML profiles");
    }
    participant_ = sdds::CreateParticipant(o.domain, topics::kParticipantProfile);
    if (participant_ == nullptr) throw std::runtime_error("cannot create the participant");
    type_->auto_fill_type_object(false);  // as shipland's participants announce types
    type_->auto_fill_type_information(false);
    type_.register_type(participant_);
    auto* out =
        participant_->create_topic(out_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* in = participant_->create_topic(in_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    writer_ = publisher_->create_datawriter_with_profile(
        out,
        topics::StepProfile(topics::StepEndpoint::kWriter, shipland::sim::TimingMode::kRealtime));
    reader_ = subscriber_->create_datareader_with_profile(
        in,
        topics::StepProfile(topics::StepEndpoint::kReader, shipland::sim::TimingMode::kRealtime),
        wait_ == Waiting::kWaitSet ? nullptr : this,
        wait_ == Waiting::kWaitSet ? fdds::StatusMask::none() : fdds::StatusMask::all());
    if (out == nullptr || in == nullptr || writer_ == nullptr || reader_ == nullptr) {
      throw std::runtime_error("cannot create the bare endpoints");
    }
    if (wait_ == Waiting::kWaitSet) {
      fdds::StatusCondition& c = reader_->get_statuscondition();
      c.set_enabled_statuses(fdds::StatusMask::data_available());
      if (waitset_.attach_condition(c) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot attach the reader's condition to a WaitSet");
      }
    }
  }
  ~BareEndpoint() override {
    reader_->set_listener(nullptr);
    if (wait_ == Waiting::kWaitSet) waitset_.detach_condition(reader_->get_statuscondition());
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool Matched() override {
    fdds::PublicationMatchedStatus p;
    fdds::SubscriptionMatchedStatus s;
    writer_->get_publication_matched_status(p);
    reader_->get_subscription_matched_status(s);
    return p.current_count > 0 && s.current_count > 0;
  }
  void Write(std::uint64_t seq) override {
    sample_.stamp().seq(seq);
    writer_->write(&sample_);
  }
  std::optional<std::uint64_t> Wait(std::uint64_t seq, std::chrono::nanoseconds t) override {
    if (wait_ == Waiting::kWaitSet) return WaitInWaitSet(seq, t);
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<std::uint64_t> got;
    cv_.wait_for(lock, t, [&] {
      while (!arrived_.empty()) {
        const std::uint64_t s = arrived_.front();
        arrived_.erase(arrived_.begin());
        if (seq == kStopSeq || s == seq) {
          got = s;
          return true;
        }
      }
      return false;
    });
    return got;
  }
  std::string DataSharingSegment() override { return SegmentName(writer_); }

  void on_data_available(fdds::DataReader* r) override {
    msg::QuadrotorState in;
    fdds::SampleInfo info;
    while (r->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (wait_ == Waiting::kAnswerInListener && in.stamp().seq() != kStopSeq) {
        Write(in.stamp().seq());  // the pong's answer, on this thread
        continue;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        arrived_.push_back(in.stamp().seq());
      }
      cv_.notify_one();
    }
  }

 private:
  fdds::TypeSupport type_{new msg::QuadrotorStatePubSubType()};
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  msg::QuadrotorState sample_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::uint64_t> arrived_;
  Waiting wait_;
  fdds::WaitSet waitset_;

  // The WaitSet's way: block until the reader has data, take it on this thread.
  std::optional<std::uint64_t> WaitInWaitSet(std::uint64_t seq, std::chrono::nanoseconds t) {
    const auto by = std::chrono::steady_clock::now() + t;
    msg::QuadrotorState in;
    fdds::SampleInfo info;
    for (;;) {
      while (reader_->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data && (seq == kStopSeq || in.stamp().seq() == seq)) {
          return in.stamp().seq();
        }
      }
      const auto left = by - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return std::nullopt;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      fdds::ConditionSeq active;
      waitset_.wait(active,
                    eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                                   static_cast<std::uint32_t>(ns % 1000000000)));
    }
  }
};

}  // namespace pingpong
