// What the recorder stores and how: the rows waiting for the next transaction, each per-step
// table's counts, and the inserts of every table (recording/schema.hpp). The recorder listens
// (recorder.cpp); this writes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ShiplandTypes.h"
#include "shipland/dds/idl_bounds.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/sim/standby.hpp"

namespace shipland::recording {

// Text from the wire (a forged ComponentStatus) may not be UTF-8: replaced, never thrown on.
inline constexpr auto kReplaceBadUtf8 = nlohmann::json::error_handler_t::replace;

struct PendingRow {
  int table = 0;
  std::int64_t seq = 0, publish_system_ns = 0, publish_steady_ns = 0;
  double sim_time_s = 0.0;
  std::int64_t receive_system_ns = 0, receive_steady_ns = 0;
  std::vector<double> values;
  std::string refused_as;         // what every consumer refuses it for; empty: valid
  std::vector<std::uint8_t> cdr;  // MCAP: the sample as its readers received it
};

// A sample the recorder did not store: from a second writer, a repeated or backward seq.
struct PendingRefusal {
  int table = 0;
  std::int64_t seq = 0, receive_system_ns = 0;
  dds::Refusal reason = dds::Refusal::kForeignWriter;
  std::string detail;
};

struct PendingStatus {
  msg::ComponentStatus status;
  std::int64_t receive_system_ns = 0;
};

// A status's process as the launch and the monitor name it ("landing_controller#standby").
std::string ProcessName(const msg::ComponentStatus& s);
// A ComponentStatus's inputs, outputs and figures as the JSON texts of its row.
std::string InputsJson(const msg::ComponentStatus& s);
std::string OutputsJson(const msg::ComponentStatus& s);
std::string FiguresJson(const msg::ComponentStatus& s);

struct StoredTable {
  std::string name, topic;
  std::unique_ptr<Statement> insert;
  std::int64_t count = 0;     // rows stored
  std::int64_t max_seq = -1;  // the newest seq stored
  std::vector<bool> seen;     // by seq, 0 ... the horizon's last step
  std::int64_t distinct = 0;  // seqs stored at least once
  std::array<std::uint32_t, dds::kRefusalReasons> refused{};  // not stored, by reason
  std::uint32_t invalid = 0;  // stored, but refused by every consumer (refused_as)
  std::string last_refusal;
  // Its rows come with another table's samples (the truth with the states): not an input.
  bool carried = false;
  // Seqs before the newest stored that are not in the recording.
  std::int64_t Missing() const { return max_seq + 1 - distinct; }
};

// Keys and values into table meta (a key again replaces its value).
void StoreMeta(Database& db, const std::vector<std::pair<std::string, std::string>>& rows);
// A file's text (the scenario stored with the recording).
// The standby components as the recording's meta keeps them: "a,b", or empty.
std::string StandbyText(const sim::StandbySettings& s);

std::string ReadText(const std::string& path);

// What the recorder counts of the rows and refusals it takes, whatever the file's format.
void CountRows(std::vector<StoredTable>& tables, const std::vector<PendingRow>& rows);
void CountRefusals(std::vector<StoredTable>& tables, const std::vector<PendingRefusal>& refusals);
// Logs the faults and touchdowns; stopped receives the components whose STOPPED status came.
void LogEvents(const std::vector<std::pair<msg::FaultEvent, std::int64_t>>& faults,
               const std::vector<std::pair<msg::Touchdown, std::int64_t>>& touchdowns,
               const std::vector<PendingStatus>& statuses, std::set<std::string>& stopped);

// SQLite: each in one statement of the open transaction.
void StoreRefusals(Database& db, const std::vector<StoredTable>& tables,
                   const std::vector<PendingRefusal>& refusals);
void StoreFaults(Database& db, const std::vector<std::pair<msg::FaultEvent, std::int64_t>>& faults);
void StoreTouchdowns(Database& db,
                     const std::vector<std::pair<msg::Touchdown, std::int64_t>>& touchdowns);
void StoreRows(std::vector<StoredTable>& tables, const std::vector<PendingRow>& rows);
void StoreStatuses(Database& db, const std::vector<PendingStatus>& statuses);

// MCAP: the event rows as the columns of their SQLite tables (RecordingReader::EventRows).
// The recorder's inputs in its ComponentStatus: one per recorded topic (store.cpp).
void AddTableInputs(const std::vector<StoredTable>& tables, msg::ComponentStatus& s);

nlohmann::json StatusJson(const PendingStatus& p);
nlohmann::json FaultJson(const msg::FaultEvent& f, std::int64_t received);
nlohmann::json TouchdownJson(const msg::Touchdown& t, std::int64_t received);
nlohmann::json RefusalJson(const StoredTable& t, const PendingRefusal& r);

}  // namespace shipland::recording
