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
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "pingpong_endpoints.hpp"
#include "shipland/security/security.hpp"

using namespace pingpong;

namespace {

constexpr const char* kPingTopic = "shipland_bench/ping";
constexpr const char* kPongTopic = "shipland_bench/pong";

std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop.store(true);
}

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
