// `shipland inject`: publishes samples of a per-step topic from a process of its own, as a
// second writer beside the real one would: for fault tests (the launch's second_writer fault
// runs it) and for a user's own. By default each sample follows the topic's newest seq (one
// ahead, at the control rate) with hostile content: full thrust for ControlCommand, NaN heave
// for VesselState; --set FIELD=VALUE changes any field of its table (dds/fields.hpp: the
// recording's column names, and the truth fields a state carries, truth_d_f_N_0 ...), --seq
// fixes the seq.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <thread>

#include "ShiplandTypesPubSubTypes.h"
#include "commands.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/fields.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/recording/codecs.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::tools {

namespace {

namespace topics = shipland::dds::topics;

struct InjectOptions {
  std::string config;
  int domain = 0;
  std::string topic;
  std::string mode;
  double duration_s = 0.0;
  std::int64_t count = 0;
  std::optional<std::uint64_t> seq;
  std::vector<std::string> sets;
  double wait_s = 10.0;
  int readers = -1;       // < 0: the topology's readers of the topic
  double settle_s = 1.0;  // after the writer has matched them
  std::string security_dir, security_mode, identity = "monitor";
};

double ParseValue(const std::string& v) {
  if (v == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (v == "inf") return std::numeric_limits<double>::infinity();
  if (v == "-inf") return -std::numeric_limits<double>::infinity();
  std::size_t used = 0;
  const double d = std::stod(v, &used);
  if (used != v.size()) throw std::invalid_argument(v);
  return d;
}

// --set FIELD=VALUE settings as fields of the type's table; false (said) for a bad one.
template <typename Sample>
bool ParseSets(const std::vector<std::string>& settings,
               std::vector<std::pair<const dds::Field<Sample>*, double>>& sets) {
  for (const auto& s : settings) {
    const auto eq = s.find('=');
    const dds::Field<Sample>* field = dds::FindField<Sample>(s.substr(0, eq));
    if (eq == std::string::npos || field == nullptr) {
      std::string names;
      for (const auto& f : dds::FieldsOf<Sample>()) names += (names.empty() ? "" : ", ") + f.name;
      spdlog::error("--set {}: expected FIELD=VALUE with FIELD one of {}", s, names);
      return false;
    }
    try {
      sets.emplace_back(field, ParseValue(s.substr(eq + 1)));
    } catch (const std::exception&) {
      spdlog::error("--set {}: '{}' is not a number (nan, inf and -inf are allowed)", s,
                    s.substr(eq + 1));
      return false;
    }
  }
  return true;
}

// Until `expected` readers of the topic have matched the writer, or --wait has passed; false
// (said) when none has.
template <typename Writer>
bool WaitForReaders(const Writer& writer, int expected, const InjectOptions& o,
                    const std::string& topic) {
  const auto by = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.wait_s);
  // Its own reader (same participant, same QoS) matches the writer at once: not a reader.
  const auto others = [&] { return std::max(0, writer.counters().matched.load() - 1); };
  while (others() < expected && std::chrono::steady_clock::now() < by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const int seen = others();
  if (seen == 0) {
    spdlog::error("no reader of {} within {} s", topic, o.wait_s);
    return false;
  }
  if (seen < expected) {
    spdlog::warn("{} of the {} readers of {} matched within {} s: publishing anyway", seen,
                 expected, topic, o.wait_s);
  }
  spdlog::info("{} reader(s) of {} matched", seen, topic);
  // The writer sees a reader before that reader has matched the writer on its side, and
  // until then the reader drops what it is sent: give discovery time to finish.
  std::this_thread::sleep_for(std::chrono::duration<double>(o.settle_s));
  return true;
}

template <typename PubSubType>
int Inject(const InjectOptions& o, const config::ScenarioConfig& sc,
           const recording::Codec<typename PubSubType::type>& codec,
           const std::function<void(typename PubSubType::type&)>& hostile) {
  using Sample = typename PubSubType::type;
  // Field settings, checked before anything joins the domain.
  std::vector<std::pair<const dds::Field<Sample>*, double>> sets;
  if (!ParseSets(o.sets, sets)) return 2;
  const sim::TimingMode mode = sc.timing.mode;
  dds::Participant p(o.domain, dds::DefaultQosFile(), topics::kParticipantProfile);
  // The real writer's newest seq, to follow it.
  const double dt = sc.scenario.sim.control_dt_s;
  // The run's deadline (realtime: from its rate), or the writer would not match its readers.
  const double deadline_s =
      mode == sim::TimingMode::kRealtime ? sim::StepDeadlineS(sc.scenario.failsafe, dt) : 0.0;
  // It follows the writer its gate locks onto, never another forger.
  dds::Reader<PubSubType> reader(
      p, codec.topic, topics::StepProfile(topics::StepEndpoint::kReader, mode), nullptr, nullptr,
      dds::MakeStepGate<Sample>(codec.topic, sc.scenario, sc.standby, dds::StepRule::kAny),
      deadline_s);
  // --set instance=1 claims to be the writer's standby (the writer stamps its instance).
  std::uint16_t instance = 0;
  for (const auto& [field, value] : sets) {
    if (field->name == "instance") instance = static_cast<std::uint16_t>(value);
  }
  dds::Writer<PubSubType> writer(p, codec.topic,
                                 topics::StepProfile(topics::StepEndpoint::kWriter, mode),
                                 deadline_s, instance);
  const auto period = std::chrono::duration<double>(dt);
  if (!o.seq) {
    const auto by = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.wait_s);
    while (!reader.mailbox().Latest() && std::chrono::steady_clock::now() < by) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!reader.mailbox().Latest()) {
      spdlog::error("no sample of {} within {} s to follow (give --seq to publish anyway)",
                    codec.topic, o.wait_s);
      return 1;
    }
  }
  // Published before discovery, a sample reaches nobody: wait until the topic's readers (as
  // the topology declares them for the mode) have matched, or --wait has passed.
  const int expected =
      o.readers >= 0 ? o.readers
                     : sim::topology::ReaderCount(codec.topic, mode, &sc.scenario, &sc.standby);
  if (!WaitForReaders(writer, expected, o, codec.topic)) return 1;
  const std::int64_t count =
      o.count > 0 ? o.count : (o.duration_s > 0 ? static_cast<std::int64_t>(o.duration_s / dt) : 1);
  std::int64_t published = 0;
  auto next = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < count; ++i) {
    Sample m;
    std::uint64_t seq = 0;
    if (o.seq) {
      seq = *o.seq;
    } else {
      const auto latest = reader.mailbox().Latest();
      m = latest->sample;
      seq = latest->sample.stamp().seq() + 1;
    }
    hostile(m);
    for (const auto& [field, value] : sets) field->set(m, value);
    dds::StampNow(m.stamp(), seq, static_cast<double>(seq) * dt);
    if (writer.Publish(m)) ++published;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  // A reader that has not yet matched this writer on its side drops the data until it has:
  // reliability repairs that, if the writer stays long enough to be asked.
  if (!writer.WaitForAcknowledgments(o.wait_s)) {
    spdlog::warn("not every reader acknowledged the samples within {} s", o.wait_s);
  }
  spdlog::info("published {} sample(s) of {}", published, codec.topic);
  std::cout << published << '\n';
  return 0;
}

int RunInject(const InjectOptions& o) {
  dds::FastDdsLogGuard log_guard;
  try {
    const config::ScenarioConfig sc = config::LoadScenarioFile(o.config, {o.mode, 0.0, "", ""});
    const auto& b = sc.scenario.controller.bounds;
    const double mass = sc.scenario.quadrotor.mass_kg;
    std::string t = o.topic;
    for (const auto& spec : sim::topology::Topics()) {
      if (t == spec.type) t = spec.name;
    }
    if (t == topics::kControlCommand) {
      return Inject<msg::ControlCommandPubSubType>(
          o, sc, recording::ControlCommandCodec(), [&](msg::ControlCommand& m) {
            for (int i = 0; i < 4; ++i) m.U0()[i] = m.U()[i] = i == 0 ? b.upper[0] : 0.0;
            m.F_total_N(mass * b.upper[0]);
            m.M_B_Nm({0.0, 0.0, 0.0});
          });
    }
    if (t == topics::kVesselState) {
      return Inject<msg::VesselStatePubSubType>(
          o, sc, recording::VesselStateCodec(),
          [](msg::VesselState& m) { m.z2_m(std::numeric_limits<double>::quiet_NaN()); });
    }
    if (t == topics::kQuadrotorState) {
      return Inject<msg::QuadrotorStatePubSubType>(o, sc, recording::QuadrotorStateCodec(),
                                                   [](msg::QuadrotorState&) {});
    }
    if (t == topics::kDisturbanceEstimate) {
      return Inject<msg::DisturbanceEstimatePubSubType>(
          o, sc, recording::DisturbanceEstimateCodec(), [](msg::DisturbanceEstimate&) {});
    }
    spdlog::error(
        "--topic {}: must be one of ControlCommand, VesselState, QuadrotorState, "
        "DisturbanceEstimate (or their topic names)",
        o.topic);
    return 2;
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace

Action AddInjectCommand(CLI::App& app) {
  auto o = std::make_shared<InjectOptions>();
  CLI::App* sub = app.add_subcommand(
      "inject",
      "Publish samples of a per-step topic as a second writer would (fault tests): by default "
      "one step ahead of the real writer, full thrust on ControlCommand, NaN heave on "
      "VesselState");
  sub->add_option("--config", o->config, "the run's scenario (its rate, mass and bounds)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--domain", o->domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  sub->add_option("--topic", o->topic,
                  "ControlCommand, VesselState, QuadrotorState or DisturbanceEstimate")
      ->required();
  sub->add_option("--mode", o->mode, "the run's timing mode (its QoS profiles)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  sub->add_option("--duration", o->duration_s, "publish at the control rate for this long (s)")
      ->check(CLI::Range(1.0e-9, 1.0e9));
  sub->add_option("--count", o->count, "publish this many samples (default 1)")
      ->check(CLI::Range(1.0e-9, 1.0e9));
  sub->add_option("--seq", o->seq, "the seq of every sample, instead of following the topic");
  sub->add_option("--set", o->sets, "FIELD=VALUE (a recording column name; nan allowed)");
  sub->add_option("--readers", o->readers,
                  "readers to wait for before publishing (default: the topology's readers of the "
                  "topic; add 1 for a recorder)")
      ->check(CLI::Range(0.0, 1.0e9));
  sub->add_option("--settle", o->settle_s,
                  "seconds to wait after they matched, so that they have matched this writer too")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e9));
  sub->add_option("--wait", o->wait_s, "seconds to wait for a sample to follow")
      ->capture_default_str()
      ->check(CLI::Range(1.0e-9, 1.0e9));
  AddSecurityOptions(*sub, &o->security_dir, &o->security_mode,
                     "it joins with the identity of --identity (a test of the permissions: only "
                     "the topic's writer may publish it)");
  sub->add_option("--identity", o->identity,
                  "with --security: whose credentials to join with (a process of the process "
                  "table, recorder, monitor, launch or bench)")
      ->capture_default_str();
  return [o] {
    if (!EnableSecurity(o->security_dir, o->security_mode, o->identity)) return 2;
    return RunInject(*o);
  };
}

}  // namespace shipland::tools
