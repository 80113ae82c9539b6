// `shipland topology`: the roles and topics as sim/topology.hpp declares them, as a table of
// who reads and writes what (the README's process table is checked against it), or in full.
#include <iostream>

#include "commands.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::tools {

namespace {

namespace topo = shipland::sim::topology;

int RunTopology(bool full) {
  std::cout << "| process | reads | writes |\n| --- | --- | --- |\n"
            << topo::ProcessTableMarkdown();
  if (!full) return 0;
  std::cout << "\n| topic | type | writer | readers (lockstep) | readers (realtime) |\n"
            << "| --- | --- | --- | --- | --- |\n";
  for (const auto& t : topo::Topics()) {
    std::string readers[2];
    for (const auto& i : topo::Inputs()) {
      if (std::string(i.topic) != t.name) continue;
      const std::string lag = i.lag > 0 ? " (step n-" + std::to_string(i.lag) + ")" : "";
      if (i.lockstep) readers[0] += std::string(readers[0].empty() ? "" : ", ") + i.reader + lag;
      if (i.realtime) {
        readers[1] += std::string(readers[1].empty() ? "" : ", ") + i.reader +
                      (i.trigger() ? " (trigger)" : "");
      }
    }
    for (auto& r : readers) {
      r = r.empty() ? "recorder" : r + ", recorder";
    }
    std::cout << "| `" << t.name << "` | `" << t.type << "` | " << t.writer << " | " << readers[0]
              << " | " << readers[1] << " |\n";
  }
  return 0;
}

}  // namespace

Action AddTopologyCommand(CLI::App& app) {
  auto full = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "topology",
      "Print the system's topology as a Markdown table: which process reads and writes which "
      "sample type (with --full, also every topic with its readers in each timing mode)");
  sub->add_flag("--full", *full, "also the topics, their writers and readers per mode");
  return [full] { return RunTopology(*full); };
}

}  // namespace shipland::tools
