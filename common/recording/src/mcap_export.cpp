// `shipland export --mcap`: a recording into one MCAP file (mcap_run.hpp).
#include <algorithm>

#include "ShiplandTypesPubSubTypes.h"
#include "mcap_run.hpp"
#include "shipland/recording/codecs.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"

namespace shipland::recording {

namespace {

struct Pending {
  std::int64_t log_ns = 0, publish_ns = 0;
  std::string channel;
  std::uint64_t seq = 0;
  std::vector<std::uint8_t> cdr;  // a step sample; else event
  nlohmann::json event;
};

// The samples of a per-step table as the DDS reader received them; complete(seq, sample,
// timing) sees each first (and completes a state with the truth it carried).
template <typename PubSubType, typename Complete>
void StepSamples(const RecordingReader& reader, std::vector<Pending>& out, Complete complete) {
  using Sample = typename PubSubType::type;
  std::map<std::int64_t, Timing> timings;
  auto samples = reader.Samples<Sample>(&timings);
  const auto& codec = CodecFor(static_cast<const Sample*>(nullptr));
  for (auto& [seq, m] : samples) {
    const Timing& t = timings.at(seq);
    complete(seq, m, t);
    Pending p;
    p.log_ns = t.receive_system_ns;
    p.publish_ns = t.publish_system_ns;
    p.channel = codec.table;
    p.seq = static_cast<std::uint64_t>(seq);
    p.cdr = CdrOf<PubSubType>(m);
    out.push_back(std::move(p));
  }
}

void AllSteps(const RecordingReader& reader, std::vector<Pending>& out,
              std::vector<std::pair<msg::LandingStatus, std::int64_t>>& statuses) {
  const auto none = [](std::int64_t, auto&, const Timing&) {};
  const std::map<std::string, std::int64_t> stored = reader.CountSamples();
  auto has = [&](const auto& codec) { return stored.count(codec.table) > 0; };
  if (has(VesselStateCodec())) {
    const auto truth = has(VesselTruthCodec()) ? reader.Samples<msg::VesselTruth>()
                                               : std::map<std::int64_t, msg::VesselTruth>{};
    StepSamples<msg::VesselStatePubSubType>(reader, out,
                                            [&](std::int64_t seq, auto& m, const Timing&) {
                                              const auto it = truth.find(seq);
                                              if (it == truth.end()) return;
                                              m.truth_d_tf_N(it->second.d_tf_N());
                                              m.truth_d_t4_Nm(it->second.d_t4_Nm());
                                              m.truth_sensor_error(it->second.sensor_error());
                                            });
  }
  if (has(VesselTruthCodec())) StepSamples<msg::VesselTruthPubSubType>(reader, out, none);
  if (has(QuadrotorStateCodec())) {
    const auto truth = has(QuadrotorTruthCodec()) ? reader.Samples<msg::QuadrotorTruth>()
                                                  : std::map<std::int64_t, msg::QuadrotorTruth>{};
    StepSamples<msg::QuadrotorStatePubSubType>(reader, out,
                                               [&](std::int64_t seq, auto& m, const Timing&) {
                                                 const auto it = truth.find(seq);
                                                 if (it == truth.end()) return;
                                                 m.truth_d_f_N(it->second.d_f_N());
                                                 m.truth_d_m_Nm(it->second.d_m_Nm());
                                               });
  }
  if (has(QuadrotorTruthCodec())) StepSamples<msg::QuadrotorTruthPubSubType>(reader, out, none);
  if (has(DisturbanceEstimateCodec()))
    StepSamples<msg::DisturbanceEstimatePubSubType>(reader, out, none);
  if (has(ControlCommandCodec())) StepSamples<msg::ControlCommandPubSubType>(reader, out, none);
  if (has(LandingStatusCodec())) {
    StepSamples<msg::LandingStatusPubSubType>(reader, out,
                                              [&](std::int64_t, const auto& m, const Timing& t) {
                                                statuses.emplace_back(m, t.receive_system_ns);
                                              });
  }
}

std::map<std::string, std::string> MetaOf(const RecordingReader& reader) {
  std::map<std::string, std::string> meta{{"recording", reader.path()}};
  for (const char* key : {"scenario_file", "scenario_yaml", "mode", "domain", "shipland_version",
                          "started_system_ns", "closed_system_ns", "final_seq"}) {
    if (const auto v = reader.FindMeta(key)) meta[key] = *v;
  }
  return meta;
}

}  // namespace

McapExportResult ExportMcap(const std::string& recording, const std::string& out,
                            const McapExportOptions& options) {
  const RecordingReader reader(recording);
  std::vector<Pending> pending;
  std::vector<std::pair<msg::LandingStatus, std::int64_t>> statuses;
  AllSteps(reader, pending, statuses);
  for (const auto& channel : EventChannels()) {
    if (channel == kModeTransitions) continue;
    for (auto& row : reader.EventRows(channel)) {
      Pending p;
      p.log_ns = row.value("receive_system_ns", std::int64_t{0});
      p.publish_ns = row.contains("publish_system_ns") && row["publish_system_ns"].is_number()
                         ? row["publish_system_ns"].get<std::int64_t>()
                         : p.log_ns;
      p.channel = channel;
      p.event = std::move(row);
      pending.push_back(std::move(p));
    }
  }
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.log_ns < b.log_ns; });
  mcap::WriterOptions w;
  w.compression = mcap::CompressionFromString(options.compression);
  w.chunk_bytes = options.chunk_bytes;
  w.library = std::string("shipland ") + SHIPLAND_VERSION_STRING;
  McapRun run(out, w, MetaOf(reader));
  std::size_t next_status = 0;
  for (const auto& p : pending) {
    // A landing phase or flight mode change, at the LandingStatus that shows it.
    while (next_status < statuses.size() && statuses[next_status].second <= p.log_ns) {
      run.Transitions(statuses[next_status].first, statuses[next_status].second);
      ++next_status;
    }
    if (p.cdr.empty()) {
      run.Event(p.channel, p.event, p.log_ns, p.publish_ns);
    } else {
      run.Step(p.channel, p.seq, p.log_ns, p.publish_ns, p.cdr);
    }
  }
  for (; next_status < statuses.size(); ++next_status) {
    run.Transitions(statuses[next_status].first, statuses[next_status].second);
  }
  run.writer().Close();
  McapExportResult r;
  r.messages = run.Counts();
  r.chunks = run.writer().stats().chunks;
  r.bytes = run.writer().stats().bytes;
  return r;
}

}  // namespace shipland::recording
