// Topics in one process, without a middleware: a sample published on a topic is delivered at
// once, in the publishing thread, to every reader of that topic (mailbox, tap, signal and
// counters, as dds::Reader does). Writers and readers match when they share a topic name and
// sample type. For unit tests of the component runtime, the monitor and the recorder.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <vector>

#include "shipland/dds/ports.hpp"

namespace shipland::dds {

class LoopbackBus {
 public:
  template <typename Sample>
  class Writer;
  template <typename Sample>
  class Reader;

  LoopbackBus() = default;
  LoopbackBus(const LoopbackBus&) = delete;
  LoopbackBus& operator=(const LoopbackBus&) = delete;

  template <typename Sample>
  std::unique_ptr<SampleWriter<Sample>> MakeWriter(const std::string& topic) {
    return std::make_unique<Writer<Sample>>(*this, topic);
  }
  template <typename Sample>
  std::unique_ptr<SampleReader<Sample>> MakeReader(
      const std::string& topic, typename SampleReader<Sample>::Tap tap, Signal* signal,
      std::unique_ptr<SampleGate<Sample>> gate = nullptr) {
    return std::make_unique<Reader<Sample>>(*this, topic, std::move(tap), signal, std::move(gate));
  }

  template <typename Sample>
  class Writer final : public SampleWriter<Sample> {
   public:
    Writer(LoopbackBus& bus, std::string topic) : bus_(bus), topic_(std::move(topic)) {
      std::lock_guard<std::recursive_mutex> lock(bus_.mutex_);
      const std::uint64_t n = ++bus_.writers_made_;
      for (int i = 0; i < 8; ++i) id_[8 + i] = static_cast<std::uint8_t>(n >> (8 * (7 - i)));
      Channel& ch = bus_.ChannelOf<Sample>(topic_);
      ch.writers.push_back(&counters_);
      counters_.matched.store(static_cast<std::int32_t>(ch.readers.size()));
      for (void* r : ch.readers) static_cast<Reader<Sample>*>(r)->counters_.matched.fetch_add(1);
    }
    ~Writer() override {
      std::lock_guard<std::recursive_mutex> lock(bus_.mutex_);
      Channel& ch = bus_.ChannelOf<Sample>(topic_);
      ch.writers.erase(std::find(ch.writers.begin(), ch.writers.end(), &counters_));
      for (void* r : ch.readers) {
        auto* reader = static_cast<Reader<Sample>*>(r);
        reader->counters_.matched.fetch_sub(1);
        if (reader->gate_) reader->gate_->WriterGone(id_);
      }
    }
    bool Publish(Sample& sample) override {
      std::lock_guard<std::recursive_mutex> lock(bus_.mutex_);
      for (void* r : bus_.ChannelOf<Sample>(topic_).readers) {
        static_cast<Reader<Sample>*>(r)->Deliver(sample, id_);
      }
      counters_.Wrote(SeqOf(sample));
      return true;
    }
    bool WaitForAcknowledgments(double) override { return true; }  // delivered in Publish
    const WriterCounters& counters() const override { return counters_; }
    const std::string& topic() const override { return topic_; }

   private:
    LoopbackBus& bus_;
    std::string topic_;
    WriterCounters counters_;
    WriterId id_{};
  };

  template <typename Sample>
  class Reader final : public SampleReader<Sample> {
   public:
    using Tap = typename SampleReader<Sample>::Tap;
    Reader(LoopbackBus& bus, std::string topic, Tap tap, Signal* signal,
           std::unique_ptr<SampleGate<Sample>> gate)
        : bus_(bus),
          topic_(std::move(topic)),
          tap_(std::move(tap)),
          signal_(signal),
          gate_(std::move(gate)) {
      std::lock_guard<std::recursive_mutex> lock(bus_.mutex_);
      Channel& ch = bus_.ChannelOf<Sample>(topic_);
      ch.readers.push_back(this);
      counters_.matched.store(static_cast<std::int32_t>(ch.writers.size()));
      for (WriterCounters* w : ch.writers) w->matched.fetch_add(1);
    }
    ~Reader() override {
      std::lock_guard<std::recursive_mutex> lock(bus_.mutex_);
      Channel& ch = bus_.ChannelOf<Sample>(topic_);
      ch.readers.erase(std::find(ch.readers.begin(), ch.readers.end(), this));
      for (WriterCounters* w : ch.writers) w->matched.fetch_sub(1);
    }
    Mailbox<Sample>& mailbox() override { return mailbox_; }
    const ReaderCounters& counters() const override { return counters_; }
    const std::string& topic() const override { return topic_; }
    void MarkUsed(const Received<Sample>& r) override {
      if constexpr (HasStamp<Sample>::value) {
        use_age_.Record(SteadyNowNs() - r.sample.stamp().publish_steady_ns(), false);
      }
    }
    std::int64_t AgeNs(const Received<Sample>& r) const override {
      if constexpr (HasStamp<Sample>::value) {
        return SteadyNowNs() - r.sample.stamp().publish_steady_ns();
      } else {
        return SteadyNowNs() - r.receive_steady_ns;
      }
    }
    // Nothing is held back but a standby's samples, which a failover due now releases.
    std::size_t Poll() override {
      if (!gate_) return 0;
      std::lock_guard<std::recursive_mutex> lock(bus_.mutex_);
      TakeOverIfDue(*gate_, counters_, SteadyNowNs(),
                    [this](const Received<Sample>& x) { Use(x); });
      return 0;
    }
    LatencyHistogram& receive_latency() override { return receive_latency_; }
    LatencyHistogram& use_age() override { return use_age_; }

   private:
    friend class Writer<Sample>;
    void Deliver(const Sample& s, const WriterId& writer) {
      Received<Sample> r;
      r.sample = s;
      r.receive_system_ns = SystemNowNs();
      r.receive_steady_ns = SteadyNowNs();
      r.writer = writer;
      if (gate_) {
        std::string field;
        if (const auto why = gate_->Check(r, &field)) {
          counters_.Refused(*why, field);
          return;
        }
      }
      Route(gate_.get(), counters_, r, [this](const Received<Sample>& x) { Use(x); });
    }
    void Use(const Received<Sample>& r) {
      if constexpr (HasStamp<Sample>::value) {
        receive_latency_.Record(r.receive_steady_ns - r.sample.stamp().publish_steady_ns(), false);
      }
      counters_.received.fetch_add(1, std::memory_order_relaxed);
      if (tap_) tap_(r);
      mailbox_.Put(Received<Sample>(r));
      if (signal_ != nullptr) signal_->Notify();
    }

    LoopbackBus& bus_;
    std::string topic_;
    Tap tap_;
    Signal* signal_;
    std::unique_ptr<SampleGate<Sample>> gate_;
    Mailbox<Sample> mailbox_;
    ReaderCounters counters_;
    LatencyHistogram receive_latency_;
    LatencyHistogram use_age_;
  };

 private:
  struct Channel {
    std::type_index type = typeid(void);
    std::vector<void*> readers;  // Reader<Sample>* of the channel's type
    std::vector<WriterCounters*> writers;
  };
  // Called with mutex_ held. Throws std::logic_error when the topic has another type.
  template <typename Sample>
  Channel& ChannelOf(const std::string& topic) {
    auto [it, added] = channels_.try_emplace(topic);
    if (added) it->second.type = typeid(Sample);
    if (it->second.type != std::type_index(typeid(Sample))) {
      throw std::logic_error("loopback topic " + topic + " used with two sample types");
    }
    return it->second;
  }

  // Recursive: a reader's loop may step on the delivering thread (timing.step_on: listener)
  // and publish from inside a delivery, as over DDS from a listener; delivery stays under the
  // lock, so that a reader's component is never reached once it is gone.
  std::recursive_mutex mutex_;
  std::map<std::string, Channel> channels_;
  std::uint64_t writers_made_ = 0;
};

}  // namespace shipland::dds
