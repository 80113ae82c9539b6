// shipland_pingpong: one DDS hop between two processes, measured as half a round trip, for
// `shipland bench`. The ping process writes a QuadrotorState on shipland_bench/ping and waits for
// the pong process to write it back on shipland_bench/pong; both use the realtime per-step QoS
// profiles of the project's XML file and its participant profile (same QoS, same transports).
//
// --impl shipland goes through the project's own path (dds::Writer, dds::Reader with its
// listener counters, latency histogram and mailbox, a loop woken by its Signal, the sample
// stamped as the components stamp it); --impl bare uses Fast DDS's DataWriter and DataReader
// directly with a listener that takes the sample and wakes the waiting thread. The ratio of the
// two is what shipland adds to a hop. Two more ways of waiting, for comparing them (timing.step_on
// and the issue of a hop's wake-ups): --impl bare-waitset, whose thread blocks in a Fast DDS
// WaitSet on the reader's DATA_AVAILABLE condition and takes the sample itself, and
// --impl bare-listener, whose pong answers on the middleware's thread inside the listener (no
// hand-off; the ping waits as bare's does). Measured on the 2-core reference machine, three
// interleaved rounds of 3 000 round trips over UDP, medians of the rounds, one hop p50 / p99:
// bare 46.7 / 88.5 us, bare-waitset 46.6 / 103.1 us, bare-listener 35.7 / 74.0 us. A WaitSet
// hands the sample to the waiting thread as the listener's wake-up does (no faster, a longer
// tail); answering on the listener saves a quarter of the hop: timing.step_on's listener.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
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
#include <sstream>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/security/security.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace sdds = shipland::dds;
namespace msg = shipland::msg;
namespace topics = shipland::dds::topics;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kPingTopic = "shipland_bench/ping";
constexpr const char* kPongTopic = "shipland_bench/pong";
constexpr std::uint64_t kStopSeq = ~std::uint64_t{0};  // ping tells pong to end

std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop.store(true);
}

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

std::string SegmentName(const fdds::DataWriter* w) {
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

bool WaitMatched(Endpoint& e, double timeout_s) {
  const auto by = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!e.Matched()) {
    if (g_stop.load() || std::chrono::steady_clock::now() > by) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

int RunPong(Endpoint& e, const Options& o) {
  if (!WaitMatched(e, o.timeout_s)) {
    std::fprintf(stderr, "pong: no ping matched within %.0f s\n", o.timeout_s);
    return 1;
  }
  while (!g_stop.load()) {
    const auto s = e.Wait(kStopSeq, std::chrono::seconds(1));
    if (!s) continue;
    if (*s == kStopSeq) break;
    e.Write(*s);
  }
  return 0;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

int RunPing(Endpoint& e, const Options& o) {
  if (!WaitMatched(e, o.timeout_s)) {
    std::fprintf(stderr, "ping: no pong matched within %.0f s\n", o.timeout_s);
    return 1;
  }
  // Matching is symmetric only once both sides have seen each other: let discovery settle.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<double> hop_us;
  hop_us.reserve(static_cast<std::size_t>(o.count));
  int lost = 0;
  for (int i = 0; i < o.warmup + o.count && !g_stop.load(); ++i) {
    const std::int64_t t0 = sdds::SteadyNowNs();
    e.Write(static_cast<std::uint64_t>(i));
    if (!e.Wait(static_cast<std::uint64_t>(i), std::chrono::seconds(1))) {
      ++lost;
      continue;
    }
    const std::int64_t t1 = sdds::SteadyNowNs();
    if (i >= o.warmup) hop_us.push_back(static_cast<double>(t1 - t0) / 2e3);
  }
  e.Write(kStopSeq);
  const bool data_sharing = std::filesystem::exists("/dev/shm/" + e.DataSharingSegment());
  if (hop_us.empty()) {
    std::fprintf(stderr, "ping: no round trip completed\n");
    return 1;
  }
  char json[512];
  std::snprintf(json, sizeof(json),
                "{\"impl\": \"%s\", \"round_trips\": %zu, \"timeouts\": %d, "
                "\"one_hop_us\": {\"p50\": %.3f, \"p99\": %.3f, \"max\": %.3f}, "
                "\"data_sharing\": %s}\n",
                o.impl.c_str(), hop_us.size(), lost, Quantile(hop_us, 0.5), Quantile(hop_us, 0.99),
                *std::max_element(hop_us.begin(), hop_us.end()), data_sharing ? "true" : "false");
  if (o.out.empty()) {
    std::fputs(json, stdout);
  } else {
    std::ofstream(o.out) << json;
  }
  // Give the stop sample time to reach the pong before this participant goes away.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "shipland_pingpong: one DDS hop between two processes (half a round trip), through "
      "shipland's endpoints or bare Fast DDS, with the project's realtime QoS; started by "
      "`shipland bench`"};
  Options o;
  o.qos = sdds::DefaultQosFile();
  app.add_option("--role", o.role, "ping (measures) or pong (answers)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--impl", o.impl,
                 "shipland, bare (a listener wakes the waiting thread), bare-waitset (the thread "
                 "waits in a Fast DDS WaitSet) or bare-listener (the pong answers in the listener)")
      ->required()
      ->check(CLI::IsMember({"shipland", "bare", "bare-waitset", "bare-listener"}));
  app.add_option("--domain", o.domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--count", o.count, "round trips measured")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--warmup", o.warmup, "round trips before measuring")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--qos", o.qos, "Fast DDS XML QoS file")->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "seconds to wait for the other side")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--out", o.out, "ping: write the JSON result here (default: stdout)");
  app.add_option("--security", o.security_dir,
                 "DDS Security: credentials from `shipland security init`; joins as bench");
  app.add_option("--security-mode", o.security_mode,
                 "encrypt, sign, message-encrypt, message-sign or clear-steps")
      ->check(CLI::IsMember(shipland::security::ModeNames()));
  CLI11_PARSE(app, argc, argv);
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  if (!o.security_dir.empty()) {
    try {
      shipland::security::Enable(o.security_dir, "local", shipland::sim::topology::kBenchTool,
                                 shipland::security::ModeFromString(o.security_mode));
    } catch (const shipland::security::SecurityError& e) {
      std::fprintf(stderr, "shipland_pingpong: %s\n", e.what());
      return 2;
    }
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  const bool ping = o.role == "ping";
  const char* out = ping ? kPingTopic : kPongTopic;
  const char* in = ping ? kPongTopic : kPingTopic;
  try {
    std::unique_ptr<Endpoint> e;
    if (o.impl == "shipland") {
      e = std::make_unique<ShiplandEndpoint>(o, out, in);
    } else {
      using W = BareEndpoint::Waiting;
      const W w = o.impl == "bare-waitset"    ? W::kWaitSet
                  : o.impl == "bare-listener" ? (ping ? W::kListenerWakes : W::kAnswerInListener)
                                              : W::kListenerWakes;
      e = std::make_unique<BareEndpoint>(o, out, in, w);
    }
    return ping ? RunPing(*e, o) : RunPong(*e, o);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "shipland_pingpong: %s\n", ex.what());
    return 1;
  }
}
