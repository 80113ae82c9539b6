#include "yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "shipland/config/scenario_config.hpp"

namespace shipland::config {

namespace {
std::string Format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

NumberCheck Positive() {
  return [](double v) { return v > 0.0 ? std::string() : std::string("must be > 0"); };
}
NumberCheck NonNegative() {
  return [](double v) { return v >= 0.0 ? std::string() : std::string("must be >= 0"); };
}
NumberCheck Seconds(bool zero_allowed) {
  return [zero_allowed](double v) {
    if ((zero_allowed ? v >= 0.0 : v > 0.0) && v <= kMaxSeconds) return std::string();
    return std::string(zero_allowed ? "must be >= 0" : "must be > 0") +
           " and at most 1e9 s (the clocks count nanoseconds in 64 bits)";
  };
}
NumberCheck Any() {
  return [](double) { return std::string(); };
}
NumberCheck OpenInterval(double lo, double hi, const std::string& unit) {
  return [=](double v) {
    if (v > lo && v < hi) return std::string();
    return "must lie strictly between " + Format(lo) + " and " + Format(hi) + " " + unit;
  };
}

namespace {
ConfigError NotYaml(const std::string& source, const YAML::ParserException& e) {
  return ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
}
}  // namespace

void CheckSize(const std::string& source, std::uintmax_t bytes) {
  if (bytes > kMaxYamlBytes) {
    throw ConfigError(source + ": " + std::to_string(bytes) + " bytes is not allowed: at most " +
                      std::to_string(kMaxYamlBytes) + " bytes (1 MiB)");
  }
}

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec) CheckSize(path, bytes);
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the " + what);
  } catch (const YAML::ParserException& e) {
    throw NotYaml(path, e);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read the " + what + ": " + e.msg);
  }
}

YAML::Node LoadYamlText(const std::string& yaml, const std::string& source) {
  CheckSize(source, yaml.size());
  try {
    return YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw NotYaml(source, e);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": cannot read it: " + e.msg);
  }
}

ConfigError FromYaml(const std::string& source, const YAML::Exception& e) {
  if (e.mark.line < 0) return ConfigError(source + ": " + e.msg);
  return ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": " + e.msg);
}

std::string Where(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

MapReader::MapReader(const YAML::Node& node, std::string path, const std::string& file)
    : node_(node), path_(std::move(path)), file_(file) {
  if (!node_.IsMap()) {
    throw ConfigError(Where(file_, node_) + ": " + (path_.empty() ? "the document" : path_) +
                      ": expected a mapping of keys to values");
  }
  // Every key a plain name, each once: yaml-cpp keeps a repeated key's pairs and a lookup
  // finds the first, so the second would never be checked (or the first never used).
  std::map<std::string, std::pair<int, YAML::Node>> first;  // line and value of each key
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key = it->first;  // a copy: the iterator's pair is a temporary
    if (!key.IsScalar()) {
      const char* what = key.IsSequence() ? "a list" : key.IsMap() ? "a mapping" : "empty";
      throw ConfigError(Where(file_, key) + ": " + (path_.empty() ? "the document" : path_) +
                        ": a key is " + what + "; a key must be a plain name");
    }
    const YAML::Node value = it->second;
    const auto [at, added] =
        first.emplace(key.Scalar(), std::make_pair(key.Mark().line + 1, value));
    if (!added) {
      const YAML::Node& before = at->second.second;
      const std::string values =
          before.IsScalar() && value.IsScalar()
              ? " as '" + before.Scalar() + "', here as '" + value.Scalar() + "'"
              : "";
      throw ConfigError(Where(file_, key) + ": " + KeyPath(key.Scalar()) +
                        ": given twice (first at line " + std::to_string(at->second.first) +
                        values + "); each key may appear once");
    }
  }
}

std::string MapReader::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::Fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  throw ConfigError(Where(file_, at.IsDefined() ? at : node_) + ": " + KeyPath(key) + ": " + what);
}

namespace {
thread_local std::set<std::string>* t_known_keys = nullptr;
}  // namespace

KnownKeys::KnownKeys() : previous_(t_known_keys) {
  t_known_keys = &keys_;
}
KnownKeys::~KnownKeys() {
  t_known_keys = previous_;
}

void MapReader::Know(const std::string& key) {
  read_.insert(key);
  if (t_known_keys == nullptr) return;
  // A list's items are one key: faults[3].at_s is faults[].at_s.
  std::string path = KeyPath(key), out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] != '[') continue;
    while (i + 1 < path.size() && path[i + 1] != ']') ++i;
  }
  t_known_keys->insert(out);
}

bool MapReader::Has(const std::string& key) {
  Know(key);
  return static_cast<bool>(node_[key]);
}

YAML::Node MapReader::Required(const std::string& key, const std::string& expected) {
  Know(key);
  const YAML::Node n = node_[key];
  if (!n) {
    throw ConfigError(Where(file_, node_) + ": " + (path_.empty() ? "the document" : path_) +
                      ": missing key '" + KeyPath(key) + "' (" + expected + ")");
  }
  return n;
}

MapReader MapReader::Map(const std::string& key) {
  const YAML::Node n = Required(key, "a mapping");
  if (!n.IsMap()) Fail(n, key, "expected a mapping of keys to values");
  return MapReader(n, KeyPath(key), file_);
}

double MapReader::ToNumber(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) Fail(n, key, "expected a number, got '" + YAML::Dump(n) + "'");
  double v = 0.0;
  if (!YAML::convert<double>::decode(n, v)) {
    Fail(n, key, "'" + n.Scalar() + "' is not a number");
  }
  if (!std::isfinite(v)) Fail(n, key, n.Scalar() + " is not allowed: must be finite");
  return v;
}

double MapReader::Number(const std::string& key, const NumberCheck& check) {
  const YAML::Node n = Required(key, "a number");
  const double v = ToNumber(n, key);
  const std::string problem = check(v);
  if (!problem.empty()) Fail(n, key, n.Scalar() + " is not allowed: " + problem);
  return v;
}

std::uint64_t MapReader::Unsigned(const std::string& key) {
  const YAML::Node n = Required(key, "a whole number >= 0");
  std::uint64_t v = 0;
  const std::string& text = n.IsScalar() ? n.Scalar() : std::string();
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || !YAML::convert<std::uint64_t>::decode(n, v)) {
    Fail(n, key, "'" + (n.IsScalar() ? text : YAML::Dump(n)) + "' is not a whole number >= 0");
  }
  return v;
}

std::string MapReader::OneOf(const std::string& key, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  const YAML::Node n = Required(key, "one of " + list);
  if (n.IsScalar()) {
    for (const auto& a : allowed) {
      if (n.Scalar() == a) return a;
    }
  }
  Fail(n, key,
       "'" + (n.IsScalar() ? n.Scalar() : YAML::Dump(n)) + "' is not allowed: must be one of " +
           list);
}

std::string MapReader::Text(const std::string& key) {
  const YAML::Node n = Required(key, "a text");
  if (!n.IsScalar() || n.Scalar().empty()) {
    Fail(n, key, "expected a non-empty text, got '" + YAML::Dump(n) + "'");
  }
  return n.Scalar();
}

bool MapReader::Bool(const std::string& key) {
  const YAML::Node n = Required(key, "true or false");
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
  Fail(n, key,
       "'" + (n.IsScalar() ? n.Scalar() : YAML::Dump(n)) +
           "' is not allowed: must be true or false");
}

void MapReader::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();  // a scalar: the constructor checked
    if (read_.count(key) == 0) {
      std::string known;
      for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(Where(file_, it->first) + ": " + KeyPath(key) +
                        ": unknown key; allowed here: " + known);
    }
  }
}

}  // namespace shipland::config
