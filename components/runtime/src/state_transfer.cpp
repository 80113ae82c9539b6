#include "shipland/components/state_transfer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "shipland/core/state_io.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/topics.hpp"

namespace shipland::components {

namespace {
constexpr std::size_t kMaxStateBytes = 262144;  // RoleState.state's bound (the IDL)
}  // namespace

const char* BuildVersion() {
  return SHIPLAND_VERSION_STRING;
}

std::uint32_t StateDigest(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t h = 2166136261u;
  for (std::uint8_t b : bytes) {
    h ^= b;
    h *= 16777619u;
  }
  return h;
}

std::string CheckRoleState(const msg::RoleState& m, const std::string& component, int own,
                           const std::string& scenario_digest, std::int64_t steps) {
  if (m.component_name().to_string() != component)
    return "";  // another component's: not for this process
  if (m.instance() == own) return "instance = " + std::to_string(m.instance()) + " (its own)";
  if (m.instance() > 1) {
    return "instance = " + std::to_string(m.instance()) + " (the run has instances 0 and 1)";
  }
  if (m.version().to_string() != BuildVersion()) {
    return "version = " + m.version().to_string() + " (this build is " + BuildVersion() +
           ": another build's layout differs)";
  }
  if (m.scenario_digest().to_string() != scenario_digest) {
    return "scenario_digest = " + m.scenario_digest().to_string() + " (this process runs " +
           scenario_digest + ")";
  }
  if (m.seq() > static_cast<std::uint64_t>(steps)) {
    return "seq = " + std::to_string(m.seq()) + " (the horizon ends at step " +
           std::to_string(steps) + ")";
  }
  if (StateDigest(m.state()) != m.digest()) {
    return "digest = " + std::to_string(m.digest()) + " (the " + std::to_string(m.state().size()) +
           " bytes of state give " + std::to_string(StateDigest(m.state())) + ")";
  }
  return "";
}

// The reader's checks: CheckRoleState, then the rule of the owner per instance (Claim). What
// passes reaches Take; another component's states and this instance's own pass unchecked, and
// Take drops them.
class StateTransfer::Gate final : public dds::SampleGate<msg::RoleState> {
 public:
  explicit Gate(StateTransfer& t) : t_(t) {}
  std::optional<dds::Refusal> Check(const dds::Received<msg::RoleState>& r,
                                    std::string* field) override {
    const msg::RoleState& m = r.sample;
    if (m.component_name().to_string() != t_.component_ || m.instance() == t_.instance_) {
      return std::nullopt;
    }
    std::string why =
        CheckRoleState(m, t_.component_, t_.instance_, t_.digest_, t_.s_.ControlSteps());
    dds::Refusal reason = dds::Refusal::kOutOfEnvelope;
    if (why.empty()) {
      why = t_.Claim(r);
      reason = dds::Refusal::kForeignWriter;
    }
    if (why.empty()) return std::nullopt;
    t_.Refuse(why);
    if (field != nullptr) *field = why;
    return reason;
  }
  void WriterGone(const dds::WriterId& w) override { t_.Gone(w); }

 private:
  StateTransfer& t_;
};

StateTransfer::StateTransfer(dds::Transport& t, std::string component, int instance,
                             std::string digest, const sim::Scenario& s,
                             const sim::StandbySettings& standby, bool lockstep, bool offers,
                             bool rejoin)
    : component_(std::move(component)),
      instance_(instance),
      digest_(std::move(digest)),
      s_(s),
      period_steps_(
          std::max<std::int64_t>(1, std::llround(standby.state_period_s / s.sim.control_dt_s))),
      rejoin_timeout_s_(standby.rejoin_timeout_s),
      lockstep_(lockstep),
      rejoin_(rejoin),
      started_ns_(dds::SteadyNowNs()) {
  if (offers) {
    writer_ = t.MakeWriter<msg::RoleStatePubSubType>(dds::topics::kRoleState,
                                                     dds::topics::kRoleStateWriterProfile);
    offered_.component_name(component_);
    offered_.instance(static_cast<std::uint16_t>(instance_));
    offered_.version(BuildVersion());
    offered_.scenario_digest(digest_);
  }
  if (rejoin) {
    reader_ = t.MakeReader<msg::RoleStatePubSubType>(
        dds::topics::kRoleState, dds::topics::kRoleStateReaderProfile,
        [this](const dds::Received<msg::RoleState>& r) { Take(r.sample, r.receive_steady_ns); },
        nullptr, std::unique_ptr<dds::SampleGate<msg::RoleState>>(std::make_unique<Gate>(*this)));
  }
}

void StateTransfer::Take(const msg::RoleState& m, std::int64_t receive_steady_ns) {
  // Another component's, or this instance's own (its writer offers what its reader hears); the
  // rest passed the gate.
  if (m.component_name().to_string() != component_ || m.instance() == instance_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!newest_ || m.seq() > newest_->seq()) {
    newest_ = m;
    newest_receive_ns_ = receive_steady_ns;
  }
}

std::string StateTransfer::Claim(const dds::Received<msg::RoleState>& r) {
  const int i = r.sample.instance();  // 0 or 1: checked
  std::lock_guard<std::mutex> lock(mutex_);
  Owner& o = owners_[static_cast<std::size_t>(i)];
  if (o.held && r.writer != o.writer) {
    const double silent_s = static_cast<double>(r.receive_steady_ns - o.last_ns) * 1e-9;
    if (silent_s <= kOwnerSilentS) {
      return "writer " + dds::WriterText(r.writer) + " on host " + std::to_string(r.writer_host) +
             " (instance " + std::to_string(i) + "'s states come from " +
             dds::WriterText(o.writer) + ")";
    }
    spdlog::warn(
        "{}: instance {}'s states now come from writer {} (the one before offered none "
        "for {:.1f} s)",
        component_, i, dds::WriterText(r.writer), silent_s);
    if (newest_ && newest_->instance() == i) newest_.reset();  // the former owner's
  }
  o.held = true;
  o.writer = r.writer;
  o.last_ns = r.receive_steady_ns;
  return "";
}

void StateTransfer::Gone(const dds::WriterId& w) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Owner& o : owners_) {
    if (o.held && o.writer == w) o.held = false;
  }
}

void StateTransfer::Refuse(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (refusals_++ == 0) spdlog::warn("{}: a RoleState refused: {}", component_, why);
  refused_ = why;
}

void StateTransfer::Offer(std::int64_t n) {
  if (writer_ == nullptr || role_ == nullptr || rejoining()) return;
  if (last_offer_ >= 0 && n - last_offer_ < period_steps_) return;
  last_offer_ = n;
  saved_.Clear();
  role_->Save(saved_);
  if (saved_.bytes().size() > kMaxStateBytes) {
    spdlog::error("{}: the role's state is {} bytes, more than RoleState holds ({}): not offered",
                  component_, saved_.bytes().size(), kMaxStateBytes);
    writer_.reset();
    return;
  }
  offered_.seq(static_cast<std::uint64_t>(n));
  offered_.sim_time_s(sim::StepTime(s_, n));
  offered_.saved_steady_ns(dds::SteadyNowNs());
  offered_.state() = saved_.bytes();  // a copy into the capacity it has
  offered_.digest(StateDigest(offered_.state()));
  writer_->Publish(offered_);
}

std::optional<std::int64_t> StateTransfer::Rejoin(const Usable& usable,
                                                  const std::function<bool()>& stop) {
  const std::int64_t give_up_ns = dds::SteadyNowNs() + dds::SecondsToNs(rejoin_timeout_s_);
  spdlog::info("{}: rejoining as the standby: waiting for the state of instance {}", component_,
               1 - instance_);
  std::int64_t passed_over = -1, passed = 0;
  std::string passed_why;  // of the last passed over
  while (!stop()) {
    std::optional<msg::RoleState> m;
    std::int64_t received_ns = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (newest_ && static_cast<std::int64_t>(newest_->seq()) > passed_over) {
        m = newest_;
        received_ns = newest_receive_ns_;
      }
    }
    if (m) {
      const std::string why = usable(static_cast<std::int64_t>(m->seq()));
      if (!why.empty()) {
        if (passed++ == 0) {
          spdlog::info("{}: the state of step {} passed over: {} (a newer one is coming)",
                       component_, m->seq(), why);
        }
        passed_why = "step " + std::to_string(m->seq()) + ": " + why;
        passed_over = static_cast<std::int64_t>(m->seq());
        m.reset();
      }
    }
    if (m) {
      // Realtime: times on the saver's steady clock move to this process's. The clocks are
      // one where the state arrived within 50 ms of its saving by the clock of both (one host);
      // else the difference at its arrival (the transit is not counted).
      double shift_s = 0.0;
      if (!lockstep_) {
        const std::int64_t d = received_ns - m->saved_steady_ns();
        shift_s = d >= 0 && d < 50'000'000 ? 0.0 : static_cast<double>(d) * 1e-9;
      }
      try {
        core::StateReader r(m->state().data(), m->state().size());
        role_->Restore(r, shift_s);
        r.End();
        restored_ = true;
        restored_step_ = static_cast<std::int64_t>(m->seq());
        spdlog::info("{}: the state of instance {} after step {} ({} bytes) restored{}", component_,
                     m->instance(), restored_step_, m->state().size(),
                     passed > 0 ? " (" + std::to_string(passed) + " passed over before it)" : "");
        return restored_step_;
      } catch (const core::StateError& e) {
        spdlog::warn("{}: the state of step {} does not parse: {}", component_, m->seq(), e.what());
        passed_over = static_cast<std::int64_t>(m->seq());
      }
    }
    if (dds::SteadyNowNs() > give_up_ns) {
      std::lock_guard<std::mutex> lock(mutex_);
      spdlog::error(
          "{}: no state of instance {} could be taken within standby.rejoin_timeout_s = {} s{}",
          component_, 1 - instance_, rejoin_timeout_s_,
          passed == 0 && refused_.empty()
              ? std::string(" (none came: is instance " + std::to_string(1 - instance_) +
                            " running, with the same standby.restart?)")
              : " (" +
                    (passed > 0 ? std::to_string(passed) + " passed over, the last " + passed_why
                                : std::string()) +
                    (passed > 0 && refusals_ > 0 ? "; " : "") +
                    (refusals_ > 0 ? std::to_string(refusals_) + " refused, the last: " + refused_
                                   : std::string()) +
                    ")");
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::nullopt;
}

std::optional<std::pair<std::int64_t, double>> StateTransfer::Hot(std::int64_t n) {
  if (!restored_ || hot_) return std::nullopt;
  hot_ = true;
  const double ms = static_cast<double>(dds::SteadyNowNs() - started_ns_) * 1e-6;
  spdlog::info(
      "{}: hot again: first output at step {}, {} step(s) after the state taken, {:.0f} ms "
      "after this process started",
      component_, n, n - restored_step_, ms);
  return std::make_pair(n - restored_step_, ms);
}

}  // namespace shipland::components
