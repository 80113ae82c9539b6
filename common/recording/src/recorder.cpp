#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "ShiplandTypesPubSubTypes.h"
#include "mcap_run.hpp"
#include "record_rows.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/status_reporter.hpp"
#include "shipland/dds/teardown.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/dds/transport.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/recording/codecs.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/recording/schema.hpp"
#include "shipland/sim/topology.hpp"
#include "store.hpp"

namespace shipland::recording {

extern const char* const kIdlText;

namespace {

namespace topics = shipland::dds::topics;

class Recorder {
 public:
  Recorder(const RecorderOptions& o)
      : config_(config::LoadScenarioFile(o.scenario_file, {o.mode, 0.0, o.standby, ""})),
        mode_(config_.timing.mode),
        final_seq_(config_.scenario.ControlSteps()),
        host_(o.host_name.empty() ? dds::HostName() : o.host_name),
        teardown_bound_s_(o.teardown_bound_s) {
    CreateStore(o.out, o.format,
                {{"scenario_file", o.scenario_file},
                 {"scenario_yaml", ReadText(o.scenario_file)},
                 {"mode", sim::ToString(mode_)},
                 {"domain", std::to_string(o.domain)},
                 {"shipland_version", SHIPLAND_VERSION_STRING},
                 {"started_system_ns", std::to_string(dds::SystemNowNs())},
                 {"final_seq", std::to_string(final_seq_)},
                 {"standby", StandbyText(config_.standby)}},
                db_, mcap_);
    const std::string qos = o.qos_file.empty() ? dds::DefaultQosFile() : o.qos_file;
    transport_ = o.loopback != nullptr ? std::make_unique<dds::Transport>(*o.loopback)
                                       : std::make_unique<dds::Transport>(
                                             o.domain, qos, topics::kRecorderParticipantProfile);
    // The simulation truth comes with the states (one sample a step where there were two) and
    // goes into its tables of old, row for row with its state's.
    Add<msg::VesselStatePubSubType>(VesselStateCodec(), &VesselTruthCodec(),
                                    &TruthOfState<msg::VesselState, msg::VesselTruth>);
    Add<msg::QuadrotorStatePubSubType>(QuadrotorStateCodec(), &QuadrotorTruthCodec(),
                                       &TruthOfState<msg::QuadrotorState, msg::QuadrotorTruth>);
    Add<msg::DisturbanceEstimatePubSubType>(DisturbanceEstimateCodec());
    Add<msg::ControlCommandPubSubType>(ControlCommandCodec());
    Add<msg::LandingStatusPubSubType>(LandingStatusCodec());
    auto keep_status = [this](const dds::Received<msg::ComponentStatus>& r) {
      std::lock_guard<std::mutex> lock(mutex_);
      status_queue_.push_back(PendingStatus{r.sample, r.receive_system_ns});
      last_status_[ProcessName(r.sample)] = std::chrono::steady_clock::now();
    };
    status_reader_ = transport_->MakeReader<msg::ComponentStatusPubSubType>(
        topics::kComponentStatus, topics::kStatusReaderProfile, keep_status);
    auto keep_fault = [this](const dds::Received<msg::FaultEvent>& r) {
      std::lock_guard<std::mutex> lock(mutex_);
      fault_queue_.push_back(std::make_pair(r.sample, r.receive_system_ns));
    };
    fault_reader_ = transport_->MakeReader<msg::FaultEventPubSubType>(
        topics::kFaultEvent, topics::kFaultReaderProfile, keep_fault);
    auto keep_touchdown = [this](const dds::Received<msg::Touchdown>& r) {
      std::lock_guard<std::mutex> lock(mutex_);
      touchdown_queue_.push_back(std::make_pair(r.sample, r.receive_system_ns));
    };
    touchdown_reader_ = transport_->MakeReader<msg::TouchdownPubSubType>(
        topics::kTouchdown, topics::kTouchdownReaderProfile, keep_touchdown);
    // The recorder reports itself too: `shipland launch` starts the components once it is
    // running (its readers exist), and the monitor shows it.
    status_ = std::make_unique<dds::StatusReporter>(
        transport_->MakeWriter<msg::ComponentStatusPubSubType>(topics::kComponentStatus,
                                                               topics::kStatusWriterProfile),
        sim::topology::kRecorder, host_, config_.digest);
    PublishStatus(msg::RUNNING);
    spdlog::info("recording domain {} ({} mode) into {}", o.domain, sim::ToString(mode_), o.out);
  }

  ~Recorder() { TearDown(); }

  // Ends the DDS side within dds::kTeardownBoundS. False when the middleware did not finish
  // (logged; the caller ends the process without it). The database is closed before.
  bool TearDown() {
    if (!transport_) return true;
    struct Entities {
      std::vector<std::shared_ptr<void>> readers;
      std::unique_ptr<dds::SampleReader<msg::ComponentStatus>> status_reader;
      std::unique_ptr<dds::SampleReader<msg::FaultEvent>> fault_reader;
      std::unique_ptr<dds::SampleReader<msg::Touchdown>> touchdown_reader;
      std::unique_ptr<dds::StatusReporter> status;
      std::unique_ptr<dds::Transport> transport;
    };
    auto e = std::make_shared<Entities>();
    e->readers = std::move(readers_);
    e->status_reader = std::move(status_reader_);
    e->fault_reader = std::move(fault_reader_);
    e->touchdown_reader = std::move(touchdown_reader_);
    e->status = std::move(status_);
    e->transport = std::move(transport_);
    return dds::TearDownWithin(sim::topology::kRecorder, teardown_bound_s_, [e] {
      // Readers first (their listeners may still be delivering), the participant last.
      e->readers.clear();
      e->status_reader.reset();
      e->fault_reader.reset();
      e->touchdown_reader.reset();
      e->status.reset();
      e->transport.reset();
    });
  }

  RecordResult Run(const std::atomic<bool>& stop) {
    const auto idle_limit = std::chrono::duration<double>(config_.timing.startup_timeout_s);
    auto last_data = std::chrono::steady_clock::now();
    auto last_chunk = last_data;
    bool any = false;
    auto next_status = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    std::optional<std::chrono::steady_clock::time_point> complete_at;
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::size_t n = Flush();
      const auto now = std::chrono::steady_clock::now();
      if (mcap_ && now - last_chunk >= std::chrono::duration<double>(kMcapChunkSeconds)) {
        mcap_->writer().FlushChunk();  // a whole chunk on disk, at most a second old
        last_chunk = now;
      }
      if (n > 0) {
        last_data = now;
        any = true;
      }
      if (now >= next_status) {
        next_status += std::chrono::seconds(1);
        PublishStatus(msg::RUNNING);
      }
      if (stop.load()) break;
      if (Complete()) {
        // The last steps are in; the final ComponentStatus of every component (with its
        // figures) follows, unless a component is on a host that has it stopped otherwise.
        if (!complete_at) complete_at = now;
        if (AllStopped() || now - *complete_at > std::chrono::seconds(3)) break;
        continue;
      }
      // A run where a component died never completes: once every role has stopped or gone
      // silent (and one has stopped), nothing more will come.
      if (any && StoppedOrGone(now)) {
        spdlog::warn(
            "every component has stopped or gone silent before the horizon's last step: "
            "stopping");
        break;
      }
      if (any && now - last_data > idle_limit) {
        spdlog::warn("no sample for {} s: stopping", config_.timing.startup_timeout_s);
        break;
      }
    }
    Flush();
    RecordResult result;
    result.reached_end = Complete();
    nlohmann::json counted = nlohmann::json::object();
    for (const auto& t : tables_) {
      result.counts[t.name] = t.count;
      result.missing[t.name] = std::max<std::int64_t>(t.Missing(), 0);
      nlohmann::json refused = nlohmann::json::object();
      for (int k = 0; k < dds::kRefusalReasons; ++k) {
        if (t.refused[k] > 0) refused[dds::ToString(static_cast<dds::Refusal>(k))] = t.refused[k];
      }
      counted[t.name] = {{"stored", t.count},     {"distinct", t.distinct},
                         {"last_seq", t.max_seq}, {"missing", result.missing[t.name]},
                         {"invalid", t.invalid},  {"refused", refused}};
    }
    CloseFile(result, counted);
    PublishStatus(msg::STOPPED);
    status_->WaitForAcknowledgments(0.5);
    result.teardown_finished = TearDown();
    return result;
  }

 private:
  // What the recorder counted, and that it closed the file: a recording without
  // closed_system_ns was cut short (the recorder killed) and holds what it had committed.
  void CloseFile(const RecordResult& result, const nlohmann::json& counted) {
    const std::vector<std::pair<std::string, std::string>> closing = {
        {"recorder_counts", counted.dump(-1, ' ', false, kReplaceBadUtf8)},
        {"reached_end", result.reached_end ? "1" : "0"},
        {"closed_system_ns", std::to_string(dds::SystemNowNs())}};
    if (mcap_) {
      mcap_->writer().AddMetadata("shipland.closed", {closing.begin(), closing.end()});
      mcap_->writer().Close();
      mcap_.reset();
    } else {
      StoreMeta(*db_, closing);
      // Back to a single file: no -wal or -shm beside the recording once it is closed.
      db_->Exec("PRAGMA journal_mode=DELETE");
      for (auto& t : tables_) t.insert.reset();
      db_.reset();
    }
  }

  // A table for the samples of codec's type (carried: they come with another table's); its
  // index.
  template <typename Sample>
  int AddTable(const Codec<Sample>& codec, bool carried) {
    StoredTable table;
    if (db_) {
      const TableSchema schema = StepTable(codec);
      db_->Exec(schema.Create());
      Statement t(*db_, TopicsTable().Insert());
      t.Bind(1, codec.topic);
      t.Bind(2, codec.table);
      t.Bind(3, codec.type_name);
      t.Bind(4, std::string(kIdlText));
      t.Step();
      table.insert = std::make_unique<Statement>(*db_, schema.Insert());
    }
    table.name = codec.table;
    table.topic = codec.topic;
    table.seen.assign(static_cast<std::size_t>(final_seq_ + 1), false);
    table.carried = carried;
    tables_.push_back(std::move(table));
    return static_cast<int>(tables_.size()) - 1;
  }

  // A per-step topic's table and its reader; with `carried`, each sample also gives a row of
  // that table (carried_of: what the sample carries of it, the simulation truth of a state).
  template <typename PubSubType, typename Sample = typename PubSubType::type,
            typename Carried = Sample>
  void Add(const Codec<Sample>& codec, const Codec<Carried>* carried = nullptr,
           Carried (*carried_of)(const Sample&) = nullptr) {
    const int index = AddTable(codec, false);
    const int carried_index = carried != nullptr ? AddTable(*carried, true) : -1;
    const Codec<Sample>* c = &codec;
    const dds::ValidationLimits limits = dds::ValidationLimits::Of(config_.scenario);
    auto reader = transport_->MakeReader<PubSubType>(
        codec.topic, dds::topics::StepProfile(dds::topics::StepEndpoint::kRecorderReader, mode_),
        [this, index, c, limits, carried, carried_index,
         carried_of](const dds::Received<Sample>& r) {
          PendingRow row = RowOf(index, *c, r.sample, r, limits);
          if (mcap_) row.cdr = CdrOf<PubSubType>(r.sample);
          std::optional<PendingRow> extra;
          if (carried != nullptr) {
            const Carried truth = carried_of(r.sample);
            extra = RowOf(carried_index, *carried, truth, r, limits);
            if constexpr (!std::is_same_v<Carried, Sample>) {
              if (mcap_) extra->cdr = TruthCdr(truth);
            }
          }
          std::lock_guard<std::mutex> lock(mutex_);
          queue_.push_back(std::move(row));
          if (extra) queue_.push_back(std::move(*extra));
        },
        nullptr,
        std::unique_ptr<dds::SampleGate<Sample>>(std::make_unique<RecordGate<Sample>>(
            [this](PendingRefusal r) {
              std::lock_guard<std::mutex> lock(mutex_);
              refusal_queue_.push_back(std::move(r));
            },
            index,
            std::make_unique<dds::StepGate<Sample>>(
                codec.topic, limits, dds::StepRule::kAny, /*check_fields=*/false,
                dds::StandbyRule::ForRecorder(config_.scenario, config_.standby, codec.topic,
                                              mode_ == sim::TimingMode::kLockstep)))),
        mode_ == sim::TimingMode::kLockstep
            ? 0.0
            : sim::topology::DeadlineS(config_.scenario, codec.topic));
    readers_.push_back(std::move(reader));
  }

  // Writes what the listeners queued, in one transaction. Returns the number of rows.
  std::size_t Flush() {
    std::vector<PendingRow> rows;
    std::vector<PendingStatus> statuses;
    std::vector<std::pair<msg::FaultEvent, std::int64_t>> faults;
    std::vector<PendingRefusal> refusals;
    std::vector<std::pair<msg::Touchdown, std::int64_t>> touchdowns;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      rows.swap(queue_);
      statuses.swap(status_queue_);
      faults.swap(fault_queue_);
      refusals.swap(refusal_queue_);
      touchdowns.swap(touchdown_queue_);
    }
    if (rows.empty() && statuses.empty() && faults.empty() && refusals.empty() &&
        touchdowns.empty()) {
      return 0;
    }
    if (db_) {
      db_->Exec("BEGIN");
      StoreRefusals(*db_, tables_, refusals);
      StoreFaults(*db_, faults);
      StoreTouchdowns(*db_, touchdowns);
      StoreRows(tables_, rows);
      StoreStatuses(*db_, statuses);
      db_->Exec("COMMIT");
    } else {
      WriteTaken(*mcap_, tables_, rows, statuses, faults, refusals, touchdowns);
    }
    CountRefusals(tables_, refusals);
    CountRows(tables_, rows);
    LogEvents(faults, touchdowns, statuses, stopped_);
    return rows.size() + statuses.size() + faults.size() + touchdowns.size();
  }

  bool StoppedOrGone(std::chrono::steady_clock::time_point now) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_.empty()) return false;
    for (const auto& role : sim::topology::RoleNames()) {
      if (stopped_.count(role)) continue;
      const auto it = last_status_.find(role);
      if (it == last_status_.end() || now - it->second < std::chrono::seconds(3)) return false;
    }
    return true;
  }

  bool AllStopped() const {
    for (const auto& role : sim::topology::RoleNames()) {
      if (!stopped_.count(role)) return false;
    }
    return true;
  }

  void PublishStatus(msg::ComponentState state) {
    if (status_) status_->Publish(state, [this](msg::ComponentStatus& s) { FillStatus(s); });
  }

  void FillStatus(msg::ComponentStatus& s) const {
    std::int64_t rows = 0;
    for (const auto& t : tables_) rows += t.count;
    s.samples_published(static_cast<std::uint64_t>(rows));  // rows stored
    AddTableInputs(tables_, s);
  }

  bool Complete() const {
    for (const auto& t : tables_) {
      if (t.max_seq < final_seq_) return false;
    }
    return true;
  }

  config::ScenarioConfig config_;
  sim::TimingMode mode_;
  std::int64_t final_seq_;
  std::unique_ptr<Database> db_;
  std::unique_ptr<McapRun> mcap_;  // format mcap: instead of db_
  std::vector<StoredTable> tables_;
  std::unique_ptr<dds::Transport> transport_;
  std::vector<std::shared_ptr<void>> readers_;
  std::unique_ptr<dds::SampleReader<msg::ComponentStatus>> status_reader_;
  std::unique_ptr<dds::SampleReader<msg::FaultEvent>> fault_reader_;
  std::vector<std::pair<msg::FaultEvent, std::int64_t>> fault_queue_;
  std::unique_ptr<dds::SampleReader<msg::Touchdown>> touchdown_reader_;
  std::vector<std::pair<msg::Touchdown, std::int64_t>> touchdown_queue_;
  std::vector<PendingRefusal> refusal_queue_;
  mutable std::mutex mutex_;
  std::vector<PendingRow> queue_;
  std::vector<PendingStatus> status_queue_;
  std::map<std::string, std::chrono::steady_clock::time_point> last_status_;  // under mutex_
  std::unique_ptr<dds::StatusReporter> status_;
  std::set<std::string> stopped_;  // components whose STOPPED status is stored
  std::string host_;
  double teardown_bound_s_;
};

}  // namespace

RecordResult Record(const RecorderOptions& options, const std::atomic<bool>& stop) {
  Recorder r(options);
  return r.Run(stop);
}

std::map<std::string, std::int64_t> CountSamples(const std::string& recording) {
  return RecordingReader(recording).CountSamples();
}

}  // namespace shipland::recording
