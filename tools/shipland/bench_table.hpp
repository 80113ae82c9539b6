// `shipland bench`'s table: the figures of bench.json for people, with the ratios that matter.
#pragma once

#include <nlohmann/json.hpp>

namespace shipland::tools {

void PrintBenchTable(const nlohmann::json& r);

}  // namespace shipland::tools
