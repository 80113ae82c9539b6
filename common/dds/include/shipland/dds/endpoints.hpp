// Typed DataWriter and DataReader wrappers. Each attaches its listener to the DataWriter or
// DataReader itself (not to the publisher or participant) and counts what the DDS status
// callbacks report. A reader's listener only hands samples off to a latest-value mailbox; the
// component's own loop reads it. No control math runs on a middleware thread.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>

#include "shipland/dds/clock.hpp"
#include "shipland/dds/latency_histogram.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/ports.hpp"

namespace shipland::dds {

inline eprosima::fastrtps::Duration_t DurationOf(double s) {
  const auto sec = static_cast<std::int32_t>(s);
  return eprosima::fastrtps::Duration_t(sec, static_cast<std::uint32_t>((s - sec) * 1e9));
}

template <typename PubSubType>
class Writer : public eprosima::fastdds::dds::DataWriterListener,
               public SampleWriter<typename PubSubType::type> {
 public:
  using Sample = typename PubSubType::type;

  // deadline_s > 0 replaces the profile's deadline (the scenario's rate decides it); instance
  // goes into the stamp of every per-step sample written (0, or 1 for a standby).
  Writer(Participant& p, const std::string& topic, const std::string& profile,
         double deadline_s = 0.0, std::uint16_t instance = 0)
      : topic_(topic), instance_(instance) {
    eprosima::fastdds::dds::DataWriterQos qos;
    if (p.publisher()->get_datawriter_qos_from_profile(profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw DdsError("no QoS profile '" + profile + "' for a writer of " + topic);
    }
    if (deadline_s > 0.0) qos.deadline().period = DurationOf(deadline_s);
    writer_ = p.publisher()->create_datawriter(p.GetTopic<PubSubType>(topic), qos, this);
    if (writer_ == nullptr) {
      throw DdsError("cannot create a writer for " + topic + " from QoS profile '" + profile + "'" +
                     (ParticipantsSecured() ? ": DDS Security: this identity's permissions do "
                                              "not allow publishing it"
                                            : ""));
    }
    publisher_ = p.publisher();
  }
  ~Writer() override {
    if (writer_ != nullptr) publisher_->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Writes the sample as it is (the caller stamps it, see StampNow), with this writer's
  // instance in its stamp.
  bool Publish(Sample& sample) override {
    if constexpr (HasStamp<Sample>::value) sample.stamp().instance(instance_);
    if (!writer_->write(&sample)) return false;
    counters_.Wrote(SeqOf(sample));
    return true;
  }

  // Blocks until every matched reliable reader acknowledged what was written, or the timeout.
  bool WaitForAcknowledgments(double timeout_s) override {
    const auto sec = static_cast<std::int32_t>(timeout_s);
    const auto nsec = static_cast<std::uint32_t>((timeout_s - sec) * 1e9);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(sec, nsec)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  const WriterCounters& counters() const override { return counters_; }
  const std::string& topic() const override { return topic_; }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override {
    counters_.offered_deadline_missed.store(static_cast<std::uint32_t>(status.total_count));
  }
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    counters_.matched.store(status.current_count);
  }

 private:
  std::string topic_;
  std::uint16_t instance_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  WriterCounters counters_;
};

// The host part of a GUID prefix (Fast DDS puts a host id in bytes 2 and 3).
inline std::uint16_t HostIdOf(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
  return static_cast<std::uint16_t>((p.value[2] << 8) | p.value[3]);
}

template <typename PubSubType>
class Reader : public eprosima::fastdds::dds::DataReaderListener,
               public SampleReader<typename PubSubType::type> {
 public:
  using Sample = typename PubSubType::type;
  // Called on the middleware thread for every sample, in order, after the mailbox is filled;
  // it must only hand the sample off (the recorder queues it).
  using Tap = typename SampleReader<Sample>::Tap;

  // gate, where given, checks every sample before anything else sees it (validation.hpp);
  // deadline_s > 0 replaces the profile's deadline (the scenario's rate decides it).
  Reader(Participant& p, const std::string& topic, const std::string& profile, Tap tap = nullptr,
         Signal* signal = nullptr, std::unique_ptr<SampleGate<Sample>> gate = nullptr,
         double deadline_s = 0.0)
      : topic_(topic),
        tap_(std::move(tap)),
        signal_(signal),
        gate_(std::move(gate)),
        subscriber_(p.subscriber()),
        own_host_(HostIdOf(p.get()->guid().guidPrefix)) {
    // The listener may be called before create_datareader returns (a writer in this process
    // delivers as soon as they match): everything it reads is set above, and it takes from
    // the DataReader it is handed, not from reader_ (seen as a SIGSEGV under a writer's flood).
    eprosima::fastdds::dds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw DdsError("no QoS profile '" + profile + "' for a reader of " + topic);
    }
    if (deadline_s > 0.0) qos.deadline().period = DurationOf(deadline_s);
    reader_ = subscriber_->create_datareader(p.GetTopic<PubSubType>(topic), qos, this);
    if (reader_ == nullptr) {
      throw DdsError("cannot create a reader for " + topic + " from QoS profile '" + profile + "'" +
                     (ParticipantsSecured() ? ": DDS Security: this identity's permissions do "
                                              "not allow subscribing to it"
                                            : ""));
    }
  }
  // A callback that Fast DDS had already begun when the listener is detached may still be
  // running (a writer in this process delivers from its own thread): the destructor refuses new
  // ones, detaches, deletes the reader and then waits until none is inside this object (a
  // "pure virtual method called" abort was seen under a writer's flood without the wait).
  ~Reader() override {
    closing_.store(true);
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
    while (in_flight_.load() > 0) std::this_thread::yield();
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  Mailbox<Sample>& mailbox() override { return mailbox_; }
  const ReaderCounters& counters() const override { return counters_; }
  const std::string& topic() const override { return topic_; }

  // The component used r (a sample of this reader) now: records how old it was.
  void MarkUsed(const Received<Sample>& r) override {
    if constexpr (HasStamp<Sample>::value) {
      const bool here = r.writer_host == own_host_;
      const std::int64_t age_ns = here ? SteadyNowNs() - r.sample.stamp().publish_steady_ns()
                                       : SystemNowNs() - r.sample.stamp().publish_system_ns();
      use_age_.Record(age_ns, !here);
    }
  }
  std::int64_t AgeNs(const Received<Sample>& r) const override {
    if constexpr (HasStamp<Sample>::value) {
      return r.writer_host == own_host_ ? SteadyNowNs() - r.sample.stamp().publish_steady_ns()
                                        : SystemNowNs() - r.sample.stamp().publish_system_ns();
    } else {
      return SteadyNowNs() - r.receive_steady_ns;
    }
  }
  // Publish -> receive of every per-step sample taken, and publish -> use of those marked used.
  LatencyHistogram& receive_latency() override { return receive_latency_; }
  LatencyHistogram& use_age() override { return use_age_; }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    const Callback c(*this);
    if (c.open) TakeAll(reader);
  }

  // Takes whatever the reader holds from the calling thread. A component's loop calls it when
  // it has waited long for an input, as a safety net for a data-available notification that
  // never came; it returns how many samples it found.
  std::size_t Poll() override { return TakeAll(reader_); }

  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override {
    const Callback c(*this);
    if (!c.open) return;
    counters_.requested_deadline_missed.store(static_cast<std::uint32_t>(status.total_count));
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override {
    const Callback c(*this);
    if (!c.open) return;
    counters_.samples_lost.store(static_cast<std::uint32_t>(status.total_count));
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus&) override {
    const Callback c(*this);
    if (!c.open) return;
    counters_.liveliness_changes.fetch_add(1);
  }
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    const Callback c(*this);
    if (!c.open) return;
    counters_.matched.store(status.current_count);
    if (gate_ && status.current_count_change < 0) {
      WriterId w{};
      for (std::size_t i = 0; i < w.size(); ++i) w[i] = status.last_publication_handle.value[i];
      gate_->WriterGone(w);
    }
  }

 private:
  // Marks a callback inside this object for the destructor; open is false once it has begun.
  struct Callback {
    explicit Callback(Reader& r) : reader(r) {
      reader.in_flight_.fetch_add(1);
      open = !reader.closing_.load();
    }
    ~Callback() { reader.in_flight_.fetch_sub(1); }
    Reader& reader;
    bool open = false;
  };

  // No lock of ours around take: Fast DDS holds the reader's own lock while it calls
  // on_data_available, so a lock taken here as well would invert the order against a poll
  // from another thread (a deadlock seen in lockstep runs).
  std::size_t TakeAll(eprosima::fastdds::dds::DataReader* reader) {
    std::size_t n = 0;
    Received<Sample> r;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&r.sample, &info) == ReturnCode_OK()) {
      if (!info.valid_data) continue;
      r.receive_system_ns = SystemNowNs();
      r.receive_steady_ns = SteadyNowNs();
      const auto& guid = info.sample_identity.writer_guid();
      r.writer_host = HostIdOf(guid.guidPrefix);
      for (std::size_t i = 0; i < 12; ++i) r.writer[i] = guid.guidPrefix.value[i];
      for (std::size_t i = 0; i < 4; ++i) r.writer[12 + i] = guid.entityId.value[i];
      if (gate_) {
        std::string field;
        if (const auto why = gate_->Check(r, &field)) {
          counters_.Refused(*why, field);
          continue;
        }
      }
      Route(gate_.get(), counters_, r, [this](const Received<Sample>& x) { Deliver(x); });
      ++n;
    }
    if (gate_) {
      TakeOverIfDue(*gate_, counters_, SteadyNowNs(),
                    [this](const Received<Sample>& x) { Deliver(x); });
    }
    return n;
  }

  // A sample the reader uses: timed, counted, tapped, put into the mailbox, signalled.
  void Deliver(const Received<Sample>& r) {
    if constexpr (HasStamp<Sample>::value) {
      const bool here = r.writer_host == own_host_;
      receive_latency_.Record(here ? r.receive_steady_ns - r.sample.stamp().publish_steady_ns()
                                   : r.receive_system_ns - r.sample.stamp().publish_system_ns(),
                              !here);
    }
    counters_.received.fetch_add(1, std::memory_order_relaxed);
    if (tap_) tap_(r);
    mailbox_.Put(Received<Sample>(r));
    if (signal_ != nullptr) signal_->Notify();
  }

  static eprosima::fastrtps::types::ReturnCode_t ReturnCode_OK() {
    return eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  std::string topic_;
  Tap tap_;
  Signal* signal_;
  std::unique_ptr<SampleGate<Sample>> gate_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Mailbox<Sample> mailbox_;
  ReaderCounters counters_;
  LatencyHistogram receive_latency_;
  LatencyHistogram use_age_;
  std::uint16_t own_host_ = 0;
  std::atomic<int> in_flight_{0};
  std::atomic<bool> closing_{false};
};

}  // namespace shipland::dds
