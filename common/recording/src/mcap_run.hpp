// A shipland run as MCAP: one channel per per-step topic (omgidl schema, the IDL the types are
// generated from; cdr messages, the bytes a DDS reader receives: encapsulation header and
// XCDR1), and json channels (with a JSON Schema) for the events: ComponentStatus, fault events,
// refused samples, touchdowns and the controller's mode and landing-phase transitions. The
// export (mcap_export.cpp) and the recorder's MCAP format both write through this.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/mcap/mcap.hpp"
#include "store.hpp"

namespace shipland::recording {

// The bytes a DDS reader receives for a sample (RTPS SerializedPayload: CDR_LE header, XCDR1).
template <typename PubSubType>
std::vector<std::uint8_t> CdrOf(const typename PubSubType::type& m) {
  PubSubType t;
  auto sample = m;  // serialize takes a non-const pointer
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.getSerializedSizeProvider(&sample)());
  if (!t.serialize(&sample, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

// The event channels, by the recording table (or derived stream) they carry.
inline constexpr const char* kModeTransitions = "mode_transition";
const std::vector<std::string>& EventChannels();

class McapRun {
 public:
  // Creates path with a channel for every per-step topic and every event stream, and a
  // metadata record "shipland" of meta (the scenario, mode, version).
  McapRun(const std::string& path, const mcap::WriterOptions& options,
          const std::map<std::string, std::string>& meta);

  // A sample of a per-step table (recording/codecs.hpp's table names); ns times.
  void Step(const std::string& table, std::uint64_t seq, std::int64_t log_ns,
            std::int64_t publish_ns, const std::vector<std::uint8_t>& cdr);
  // A row of an event channel (EventChannels()).
  void Event(const std::string& channel, const nlohmann::json& row, std::int64_t log_ns,
             std::int64_t publish_ns);
  // A LandingStatus: a mode_transition event where its flight mode or landing phase changes.
  void Transitions(const msg::LandingStatus& s, std::int64_t log_ns);

  mcap::Writer& writer() { return writer_; }
  // Messages written per channel topic.
  std::map<std::string, std::uint64_t> Counts() const;

 private:
  mcap::Writer writer_;
  std::map<std::string, std::uint16_t> channels_;  // by table or event name
  std::map<std::uint16_t, std::string> topics_;
  std::map<std::string, std::uint32_t> sequence_;
  std::optional<std::uint8_t> flight_mode_, landing_phase_;
};

// The recorder's MCAP format: what one of its flushes took (store.hpp), into run.
void WriteTaken(McapRun& run, const std::vector<StoredTable>& tables,
                const std::vector<PendingRow>& rows, const std::vector<PendingStatus>& statuses,
                const std::vector<std::pair<msg::FaultEvent, std::int64_t>>& faults,
                const std::vector<PendingRefusal>& refusals,
                const std::vector<std::pair<msg::Touchdown, std::int64_t>>& touchdowns);

// A new recording's file at `out` (any old one removed) in `format` (sqlite: its tables
// created and its meta stored; mcap: the run's MCAP with the meta as metadata).
void CreateStore(const std::string& out, const std::string& format,
                 const std::vector<std::pair<std::string, std::string>>& meta,
                 std::unique_ptr<Database>& db, std::unique_ptr<McapRun>& mcap);

}  // namespace shipland::recording
