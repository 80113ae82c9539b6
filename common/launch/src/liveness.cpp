#include "shipland/launch/liveness.hpp"

#include <algorithm>

namespace shipland::launch {

namespace {
const monitor::ComponentView* Find(const monitor::Snapshot& s, const std::string& name) {
  for (const auto& c : s.components) {
    if (c.name == name) return &c;
  }
  return nullptr;
}
}  // namespace

std::vector<Finding> LivenessJudge::JudgeLocal(const monitor::Snapshot& s,
                                               const std::vector<Local>& children,
                                               double since_start_s, bool judge_silence) {
  using K = Finding::Kind;
  std::vector<Finding> out;
  for (const Local& c : children) {
    const monitor::ComponentView* v = Find(s, c.name);
    const bool heard = v != nullptr && v->status_age_s >= 0;
    // A status under this name from another process of this host is not the child's.
    const bool here = heard && std::find(s_.host_names.begin(), s_.host_names.end(), v->host) !=
                                   s_.host_names.end();
    // A restarted child: the dead one's statuses until its own come.
    if (here && c.previous_pid != 0 && v->pid == c.previous_pid) continue;
    if (here && v->pid != c.pid && silent_.insert(c.name + "@pid").second) {
      out.push_back({K::kImpersonated, c.name, v->status_age_s, v->pid, v->host});
    }
    if (!heard) {
      if (since_start_s > s_.startup_s) out.push_back({K::kNeverStarted, c.name});
    } else if (v->state == monitor::State::kMissing) {
      if (!c.silence_excused && judge_silence && silent_.insert(c.name).second) {
        out.push_back({K::kSilent, c.name, v->status_age_s});
      }
    } else if (silent_.erase(c.name) > 0) {
      out.push_back({K::kHeardAgain, c.name, v->status_age_s});
    }
  }
  return out;
}

std::vector<Finding> LivenessJudge::JudgeRemote(const monitor::Snapshot& s,
                                                const std::vector<std::string>& remote,
                                                double since_start_s, bool judge_silence) {
  using K = Finding::Kind;
  std::vector<Finding> out;
  for (const std::string& c : remote) {
    const monitor::ComponentView* v = Find(s, c);
    if (v == nullptr || v->status_age_s < 0) {
      if (since_start_s > s_.peer_timeout_s) out.push_back({K::kNotDiscovered, c});
      continue;
    }
    if (discovered_.insert(c).second) out.push_back({K::kDiscovered, c, v->status_age_s});
    // Another host's silence may be the network's: quiet first, lost after the peer timeout (a
    // link that comes back brings the streams back without a restart).
    if (v->state == monitor::State::kStopped || v->status_age_s <= s_.status_timeout_s) {
      if (silent_.erase(c) > 0) out.push_back({K::kHeardAgain, c, v->status_age_s});
      continue;
    }
    if (!judge_silence) continue;
    if (silent_.insert(c).second) out.push_back({K::kRemoteQuiet, c, v->status_age_s});
    if (v->status_age_s > s_.peer_timeout_s) out.push_back({K::kRemoteLost, c, v->status_age_s});
  }
  return out;
}

}  // namespace shipland::launch
