// For the tests of bad input files: a shipped file's text, that text with one edit, and the
// message a loader refuses a text with.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "shipland/config/scenario_config.hpp"

namespace shipland::testing {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// text with its first `from` replaced by `to`; `from` must be there.
inline std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// configs/paper.yaml with another horizon (seconds, as YAML writes them) and, where given,
// another timing mode, written into the temporary directory as `name`; its path.
inline std::string PaperWithHorizon(const std::string& horizon_s, const std::string& name,
                                    const std::string& mode = "") {
  std::string s = ReadText(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml");
  s = Replaced(s, "horizon_s: 60.0", "horizon_s: " + horizon_s);
  if (!mode.empty()) s = Replaced(s, "mode: lockstep", "mode: " + mode);
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << s;
  return path.string();
}

// The ConfigError message of load(), which must throw one.
template <typename Load>
std::string RefusalOf(Load load) {
  try {
    load();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

}  // namespace shipland::testing
