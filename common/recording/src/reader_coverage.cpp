// What a recording holds and lacks: each per-step topic's coverage (stored, missing, lost or
// never published) and the samples that are not finite.
#include <algorithm>
#include <cmath>
#include <set>

#include "shipland/dds/endpoints_common.hpp"
#include "shipland/recording/codecs.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/schema.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::recording {

namespace {

// "VesselState" for "shipland::msg::VesselState" or "VesselState".
std::string ShortType(const std::string& type_name) {
  const auto at = type_name.rfind(':');
  return at == std::string::npos ? type_name : type_name.substr(at + 1);
}

}  // namespace

std::vector<TopicCoverage> RecordingReader::Coverage() const {
  // The writers' latest OutputStatus per topic.
  std::map<std::string, std::pair<std::int64_t, std::int64_t>> written;
  for (const auto& st : ComponentStatuses()) {
    for (const auto& o : st.outputs) {
      written[o.value("topic", std::string())] = {o.value("published", std::int64_t{0}),
                                                  o.value("last_seq", std::int64_t{-1})};
    }
  }
  std::map<std::string, std::int64_t> refused;
  if (HasTable(*db_, "refused")) {
    Statement r(*db_, "SELECT table_name, COUNT(*) FROM refused GROUP BY table_name");
    while (r.Step()) refused[r.Text(0)] = r.Int(1);
  }
  std::vector<TopicCoverage> out;
  for (const auto& t : Topics()) {
    if (!IsStepTable(t.table)) continue;
    TopicCoverage c;
    c.table = t.table;
    c.topic = t.topic;
    {
      Statement n(*db_, "SELECT COUNT(*) FROM " + t.table);
      n.Step();
      c.stored = n.Int(0);
    }
    if (HasColumn(*db_, t.table, "refused_as")) {
      Statement n(*db_, "SELECT COUNT(*) FROM " + t.table + " WHERE refused_as IS NOT NULL");
      n.Step();
      c.invalid = n.Int(0);
    }
    Statement seqs(*db_, "SELECT DISTINCT seq FROM " + t.table + " ORDER BY seq");
    std::int64_t expect = 0;
    while (seqs.Step()) {
      const std::int64_t k = seqs.Int(0);
      if (k < 0 || k > kMaxSeq) continue;  // not a step of any run
      if (k > expect) {
        c.missing += k - expect;
        if (c.ranges.size() < 10) c.ranges.emplace_back(expect, k - 1);
      }
      ++c.distinct;
      c.last_seq = k;
      expect = k + 1;
    }
    // The truth's rows come with the states (a recording made before counts them apart).
    auto w = written.find(t.topic);
    if (w == written.end()) w = written.find(sim::topology::CarrierOf(t.topic));
    if (w != written.end()) {
      c.published = std::clamp<std::int64_t>(w->second.first, 0, kMaxSeq);
      c.writer_last_seq = std::clamp<std::int64_t>(w->second.second, -1, kMaxSeq);
    }
    const auto r = refused.find(t.table);
    if (r != refused.end()) c.refused = r->second;
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<NonFinite> RecordingReader::NonFiniteSamples() const {
  // The fields each topic's corrupt faults set to NaN.
  std::map<std::string, std::set<std::string>> corrupted;
  for (const auto& f : FaultEvents()) {
    if (f.Kind() == config::FaultSpec::Kind::kCorrupt) corrupted[f.topic].insert(f.field);
  }
  std::vector<NonFinite> out;
  for (const auto& t : Topics()) {
    if (!IsStepTable(t.table)) continue;
    const std::vector<std::string> fields = StepFieldNames(t.table);
    const bool marked = HasColumn(*db_, t.table, "refused_as");
    std::string cols = "seq, sim_time_s";
    for (const auto& f : fields) cols += ", " + f;
    cols += marked ? ", refused_as" : ", NULL";
    Statement s(*db_, "SELECT " + cols + " FROM " + t.table + " ORDER BY seq, rowid");
    const int mark_col = static_cast<int>(2 + fields.size());
    // A fault names its topic by the DDS name (the schedule's file by the type's).
    std::set<std::string> faulted_fields;
    for (const auto& name : {t.topic, ShortType(t.type_name)}) {
      if (const auto it = corrupted.find(name); it != corrupted.end()) {
        faulted_fields.insert(it->second.begin(), it->second.end());
      }
    }
    const std::set<std::string>* faulted = faulted_fields.empty() ? nullptr : &faulted_fields;
    NonFinite nf;
    nf.table = t.table;
    nf.topic = t.topic;
    while (s.Step()) {
      std::string bad;
      bool explained = true;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const int col = static_cast<int>(2 + i);
        // SQLite keeps a NaN as NULL.
        if (!s.IsNull(col) && std::isfinite(s.Double(col))) continue;
        bad += (bad.empty() ? "" : ", ") + fields[i];
        if (faulted == nullptr || faulted->count(fields[i]) == 0) explained = false;
      }
      // Finite but refused by every consumer for what it holds (outside the envelope).
      if (bad.empty() && !s.IsNull(mark_col)) {
        const std::string why = s.Text(mark_col);
        if (why.rfind(dds::ToString(dds::Refusal::kOutOfEnvelope), 0) == 0 ||
            why.rfind(dds::ToString(dds::Refusal::kNotFinite), 0) == 0) {
          bad = why;
          explained = false;
        }
      }
      if (bad.empty()) continue;
      ++nf.samples;
      if (explained) {
        ++nf.injected;
      } else if (nf.first_seq < 0) {
        nf.first_seq = s.Int(0);
        nf.first_t_s = s.Double(1);
        nf.first_fields = bad;
      }
    }
    if (nf.samples > 0) out.push_back(std::move(nf));
  }
  return out;
}

}  // namespace shipland::recording
