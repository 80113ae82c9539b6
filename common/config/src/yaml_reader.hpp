// A strict reader over one YAML mapping: each key read is remembered so that Finish() can
// refuse the ones nobody asked for, and each failure names file, line, key path and value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <set>
#include <string>

#include "shipland/config/scenario_config.hpp"

namespace shipland::config {

// A check on one number; returns an empty string if fine, else what is allowed.
using NumberCheck = std::function<std::string(double)>;
NumberCheck Positive();
NumberCheck NonNegative();
// A time in seconds: > 0 (or >= 0 with zero_allowed) and at most kMaxSeconds, so that every
// clock and timer it reaches (nanoseconds in 64 bits) can hold it.
inline constexpr double kMaxSeconds = 1.0e9;
NumberCheck Seconds(bool zero_allowed = false);
NumberCheck Any();
NumberCheck OpenInterval(double lo, double hi, const std::string& unit);

class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& file);

  bool Has(const std::string& key);
  MapReader Map(const std::string& key);
  double Number(const std::string& key, const NumberCheck& check);
  std::uint64_t Unsigned(const std::string& key);
  std::string OneOf(const std::string& key, const std::vector<std::string>& allowed);
  std::string Text(const std::string& key);  // a non-empty scalar
  bool Bool(const std::string& key);         // true or false
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const std::string& key, const NumberCheck& check);

  // Refuses any key that was not read.
  void Finish() const;

  std::string KeyPath(const std::string& key) const;
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key,
                         const std::string& what) const;
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

 private:
  YAML::Node Required(const std::string& key, const std::string& expected);
  // key is read: remembered for Finish, and for a KnownKeys of this thread.
  void Know(const std::string& key);
  double ToNumber(const YAML::Node& n, const std::string& key) const;

  YAML::Node node_;
  std::string path_;
  std::string file_;
  std::set<std::string> read_;
};

// A YAML document from a file or a text; throws ConfigError naming the file ("cannot open the
// <what>") or the line and column where the YAML is not valid.
// A YAML file or text larger than this is refused before it is parsed.
inline constexpr std::uintmax_t kMaxYamlBytes = 1u << 20;
YAML::Node LoadYamlFile(const std::string& path, const std::string& what);
YAML::Node LoadYamlText(const std::string& yaml, const std::string& source);
// A yaml-cpp exception that got past the readers (a conversion of a node the reader did not
// expect) as a ConfigError at its place in source.
ConfigError FromYaml(const std::string& source, const YAML::Exception& e);

// Location prefix "file:line:column" of a node (1-based), or "file" when unknown.
std::string Where(const std::string& file, const YAML::Node& n);

template <int N>
Eigen::Matrix<double, N, 1> MapReader::Vector(const std::string& key, const NumberCheck& check) {
  const YAML::Node n = Required(key, "a list of " + std::to_string(N) + " numbers");
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) {
    Fail(n, key,
         "expected a list of " + std::to_string(N) + " numbers, got " +
             (n.IsSequence() ? "a list of " + std::to_string(n.size())
                             : std::string("'") + YAML::Dump(n) + "'"));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    v[i] = ToNumber(n[i], item);
    const std::string problem = check(v[i]);
    if (!problem.empty()) {
      Fail(n[i], item, n[i].Scalar() + " is not allowed: " + problem);
    }
  }
  return v;
}

}  // namespace shipland::config
