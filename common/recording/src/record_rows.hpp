// What the recorder makes of a received sample (private to shipland_recording): its row, the
// simulation truth a state carries, and the gate that queues each refusal for table `refused`.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ShiplandTypesPubSubTypes.h"
#include "mcap_run.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/recording/codecs.hpp"
#include "store.hpp"

namespace shipland::recording {

// Refuses what the recorder does not store (a second writer, a repeated or backward seq),
// queued into table `refused` with its reason.
template <typename Sample>
class RecordGate final : public dds::SampleGate<Sample> {
 public:
  RecordGate(std::function<void(PendingRefusal)> refused, int table,
             std::unique_ptr<dds::SampleGate<Sample>> inner)
      : refused_(std::move(refused)), table_(table), inner_(std::move(inner)) {}
  std::optional<dds::Refusal> Check(const dds::Received<Sample>& s, std::string* field) override {
    std::string detail;
    const auto why = inner_->Check(s, &detail);
    if (why) {
      refused_(PendingRefusal{table_, dds::SeqOf(s.sample), s.receive_system_ns, *why, detail});
    }
    if (field != nullptr) *field = detail;
    return why;
  }
  void WriterGone(const dds::WriterId& w) override { inner_->WriterGone(w); }
  // A standby's samples: the recorder stores the instance its consumers would use (the same
  // rule), each row with the instance that wrote it.
  bool Use(const dds::Received<Sample>& s) override { return inner_->Use(s); }
  std::optional<dds::Failover> TakeOver(std::int64_t now_ns,
                                        std::vector<dds::Received<Sample>>& out) override {
    return inner_->TakeOver(now_ns, out);
  }

 private:
  std::function<void(PendingRefusal)> refused_;
  int table_;
  std::unique_ptr<dds::SampleGate<Sample>> inner_;
};

// The simulation truth a state carries, as its own sample (VesselTruth, QuadrotorTruth).
template <typename State, typename Truth>
Truth TruthOfState(const State& m) {
  return dds::TruthOf(m);
}

// A truth sample's CDR, for an MCAP recording.
inline std::vector<std::uint8_t> TruthCdr(const msg::VesselTruth& m) {
  return CdrOf<msg::VesselTruthPubSubType>(m);
}
inline std::vector<std::uint8_t> TruthCdr(const msg::QuadrotorTruth& m) {
  return CdrOf<msg::QuadrotorTruthPubSubType>(m);
}

// The row of a received sample (or of what it carries) for table `index`.
template <typename Sample, typename Of>
PendingRow RowOf(int index, const Codec<Of>& codec, const Of& m, const dds::Received<Sample>& r,
                 const dds::ValidationLimits& limits) {
  PendingRow row;
  row.table = index;
  row.seq = static_cast<std::int64_t>(m.stamp().seq());
  row.publish_system_ns = m.stamp().publish_system_ns();
  row.publish_steady_ns = m.stamp().publish_steady_ns();
  row.sim_time_s = m.stamp().sim_time_s();
  row.receive_system_ns = r.receive_system_ns;
  row.receive_steady_ns = r.receive_steady_ns;
  row.values.reserve(codec.fields.size());
  for (const auto& f : codec.fields) row.values.push_back(f.get(m));
  if (const auto p = dds::CheckFields(m, limits)) {
    row.refused_as = std::string(dds::ToString(p->reason)) + ": " + p->field;
  }
  return row;
}

}  // namespace shipland::recording
