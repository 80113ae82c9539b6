// A realtime run's figures (monitor/run_figures.hpp, what `shipland bench` reports) from the
// ComponentStatus rows of a recorded run: tests/fixtures/realtime_status.json holds the
// component_status table of a 4 s realtime launch of configs/paper.yaml
// (tools/make_status_fixture.sh made it).
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "shipland/monitor/run_figures.hpp"

namespace monitor = shipland::monitor;

namespace {

std::vector<monitor::RecordedStatus> Fixture() {
  std::ifstream in(std::string(SHIPLAND_SOURCE_DIR) + "/tests/fixtures/realtime_status.json");
  const nlohmann::json rows = nlohmann::json::parse(in);
  std::vector<monitor::RecordedStatus> out;
  for (const auto& r : rows) {
    monitor::RecordedStatus s;
    s.component = r["component"].get<std::string>();
    s.running = r["state"] == "running";
    s.publish_system_ns = r["publish_system_ns"];
    s.cpu_time_s = r["cpu_time_s"];
    s.offered_deadline_missed = r["offered_deadline_missed"];
    s.inputs = r["inputs"];
    s.figures = r["figures"].get<std::map<std::string, double>>();
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST(RunFigures, EveryInputOfEveryConsumerWithItsLatencyAndEveryComponentsCpu) {
  const auto statuses = Fixture();
  ASSERT_GT(statuses.size(), 10u);
  // The monitor "joined" after the last status: all CPU figures are without it.
  std::int64_t last = 0;
  for (const auto& s : statuses) last = std::max(last, s.publish_system_ns);
  const nlohmann::json f = monitor::RunFigures(statuses, last + 1);
  // The seven inputs of the realtime topology (the recorder's left out), each received, with
  // p50 <= p99 <= max, and the received count the largest any status of the consumer said.
  std::set<std::pair<std::string, std::string>> inputs;
  std::uint64_t misses = 0;
  for (const auto& i : f["inputs"]) {
    inputs.insert({i["topic"].get<std::string>(), i["consumer"].get<std::string>()});
    EXPECT_GT(i["received"].get<std::uint64_t>(), 0u) << i;
    EXPECT_GT(i["latency_p50_us"].get<double>(), 0.0) << i;
    EXPECT_LE(i["latency_p50_us"].get<double>(), i["latency_p99_us"].get<double>()) << i;
    EXPECT_LE(i["latency_p99_us"].get<double>(), i["latency_max_us"].get<double>()) << i;
    std::uint64_t largest = 0;
    for (const auto& s : statuses) {
      if (s.component != i["consumer"]) continue;
      for (const auto& in : s.inputs) {
        if (in["topic"] == i["topic"])
          largest = std::max(largest, in["received"].get<std::uint64_t>());
      }
    }
    EXPECT_EQ(i["received"].get<std::uint64_t>(), largest) << i;
    misses += i["deadline_missed"].get<std::uint64_t>();
  }
  EXPECT_EQ(inputs.size(), 7u);
  EXPECT_EQ(f["deadline_missed_total"].get<std::uint64_t>(), misses);
  // Four components (not the recorder), each with its CPU use before the monitor joined.
  ASSERT_EQ(f["components"].size(), 4u);
  for (const auto& c : f["components"]) {
    EXPECT_NE(c["name"], "recorder");
    ASSERT_TRUE(c["cpu_percent_without_monitor"].is_number()) << c;
    EXPECT_GT(c["cpu_percent_without_monitor"].get<double>(), 0.0) << c;
    EXPECT_LT(c["cpu_percent_without_monitor"].get<double>(), 200.0) << c;
    EXPECT_TRUE(c["cpu_percent_with_monitor"].is_null()) << "no status after the monitor joined";
  }
  // The plant's state->command latency from its final status.
  const nlohmann::json e = monitor::EndToEnd(statuses);
  EXPECT_GT(e["commands"].get<std::int64_t>(), 0);
  EXPECT_LE(e["p50_us"].get<double>(), e["p99_us"].get<double>());
  EXPECT_LE(e["p99_us"].get<double>(), e["max_us"].get<double>());
}

TEST(RunFigures, CpuUseIsTheCpuTimeOverTheSpanAndNeedsTwoStatuses) {
  EXPECT_DOUBLE_EQ(monitor::CpuPercent(1.0, 0, 1.5, 2'000'000'000), 25.0);
  const std::vector<std::pair<std::int64_t, double>> rows = {
      {1'000'000'000, 0.1}, {2'000'000'000, 0.3}, {3'000'000'000, 0.4}};
  EXPECT_DOUBLE_EQ(*monitor::CpuPercentWithin(rows, 0, 4'000'000'000), 15.0);
  EXPECT_DOUBLE_EQ(*monitor::CpuPercentWithin(rows, 2'000'000'000, 3'000'000'000), 10.0);
  EXPECT_FALSE(monitor::CpuPercentWithin(rows, 2'500'000'000, 4'000'000'000));
  EXPECT_THROW(monitor::EndToEnd({}), std::runtime_error);
}
