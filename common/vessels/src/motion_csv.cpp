// CSV motion logs: the header names each column's quantity and unit (motion_quantities.hpp),
// every cell is checked, absent rates are derived.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <utility>

#include "motion_quantities.hpp"
#include "shipland/vessels/motion_stream.hpp"

namespace shipland::vessels {

using namespace detail;

namespace {

std::string Allowed(const QuantitySpec& q) {
  std::string out;
  for (const auto& u : q.units)
    out += (out.empty() ? "" : ", ") + std::string(q.name) + "_" + u.name;
  return out;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// The header row: which column holds each quantity, and its unit's factor to SI.
struct Columns {
  std::vector<std::string> header;
  std::vector<int> column_of = std::vector<int>(kCount, -1);
  std::vector<double> scale = std::vector<double>(kCount, 1.0);
};

// The quantity a header cell names (the longest quantity name that prefixes it, followed by
// '_') and its unit.
void ReadHeaderCell(Columns& c, std::size_t col, const std::string& where) {
  const auto& specs = Specs();
  const std::string& name = c.header[col];
  int best = -1;
  for (int q = 0; q < kCount; ++q) {
    const std::string p = std::string(specs[q].name) + "_";
    if (name.rfind(p, 0) == 0 && (best < 0 || p.size() > std::string(specs[best].name).size() + 1))
      best = q;
  }
  if (best < 0) {
    std::string known;
    for (const auto& s : specs)
      known += (known.empty() ? "" : ", ") + std::string(s.name) + "_<unit>";
    throw StreamError(where + ": unknown column; known: " + known);
  }
  const std::string unit = name.substr(std::string(specs[best].name).size() + 1);
  bool found = false;
  for (const auto& u : specs[best].units) {
    if (unit == u.name) {
      c.scale[best] = u.to_si;
      found = true;
    }
  }
  if (!found) {
    throw StreamError(where + ": unit '" + unit + "' is not declared for " + specs[best].name +
                      "; allowed: " + Allowed(specs[best]));
  }
  if (c.column_of[best] >= 0) throw StreamError(where + ": " + specs[best].name + " appears twice");
  c.column_of[best] = static_cast<int>(col);
}

// The first non-empty line, every required quantity present.
Columns ReadHeader(std::istream& in, const std::string& source, std::size_t& line_no) {
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (!Trim(line).empty()) break;
  }
  if (Trim(line).empty()) throw StreamError(source + ": the file is empty (expected a header row)");
  Columns c;
  c.header = Split(line);
  for (std::size_t col = 0; col < c.header.size(); ++col) {
    ReadHeaderCell(c, col,
                   source + ":" + std::to_string(line_no) + ": column " + std::to_string(col + 1) +
                       " '" + c.header[col] + "'");
  }
  const auto& specs = Specs();
  for (int q = 0; q < kCount; ++q) {
    if (specs[q].required && c.column_of[q] < 0) {
      throw StreamError(source + ":" + std::to_string(line_no) + ": missing required column " +
                        specs[q].name + " (as " + Allowed(specs[q]) + ")");
    }
  }
  return c;
}

// One cell as SI: a finite number inside the envelope of its quantity.
double ReadCell(const std::string& cell, Quantity q, double scale, const std::string& col) {
  const auto& spec = Specs()[q];
  char* end = nullptr;
  const double x = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end == cell.c_str() || *end != '\0') {
    throw StreamError(col + ": '" + cell + "' is not a number");
  }
  if (!std::isfinite(x)) throw StreamError(col + ": " + cell + " is not allowed: must be finite");
  const double si = x * scale;
  if (!(std::abs(si) <= spec.max_abs)) {
    std::ostringstream msg;
    msg << col << ": " << cell << " is not allowed: |" << spec.name << "| must be at most "
        << spec.max_abs << " " << spec.units[0].name << " (failsafe.envelope)";
    throw StreamError(msg.str());
  }
  return si;
}

// The newest row's time after the previous row's: strictly later, by at most the allowed gap.
void CheckRowTime(const std::vector<double>& t, const std::string& cell, const std::string& col,
                  const CsvOptions& options) {
  const std::size_t n = t.size();
  if (n < 2) return;
  if (t[n - 1] <= t[n - 2]) {
    throw StreamError(col + ": " + cell +
                      (t[n - 1] == t[n - 2] ? " repeats the previous row's time"
                                            : " is before the previous row's time") +
                      " (time must increase strictly)");
  }
  if (t[n - 1] - t[n - 2] > options.max_gap_s) {
    std::ostringstream gap;
    gap << col << ": a gap of " << t[n - 1] - t[n - 2]
        << " s after the previous row is longer than the "
        << "allowed " << options.max_gap_s << " s";
    throw StreamError(gap.str());
  }
}

// The data rows: each quantity's column in SI, and the file line of each row.
struct Rows {
  std::vector<std::vector<double>> v = std::vector<std::vector<double>>(kCount);
  std::vector<std::size_t> line;
};

Rows ReadRows(std::istream& in, const Columns& c, const std::string& source, std::size_t line_no,
              const CsvOptions& options) {
  Rows r;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const std::vector<std::string> cells = Split(line);
    const std::string at = source + ":" + std::to_string(line_no);
    if (cells.size() != c.header.size()) {
      throw StreamError(at + ": " + std::to_string(cells.size()) + " cells, the header has " +
                        std::to_string(c.header.size()));
    }
    for (int q = 0; q < kCount; ++q) {
      if (c.column_of[q] < 0) continue;
      const auto col = static_cast<std::size_t>(c.column_of[q]);
      r.v[q].push_back(
          ReadCell(cells[col], static_cast<Quantity>(q), c.scale[q],
                   at + ": column " + std::to_string(col + 1) + " '" + c.header[col] + "'"));
    }
    r.line.push_back(line_no);
    if (r.line.size() > kMaxRows) {
      throw StreamError(at + ": more than " + std::to_string(kMaxRows) +
                        " data rows are not allowed");
    }
    const auto tcol = static_cast<std::size_t>(c.column_of[kT]);
    CheckRowTime(r.v[kT], cells[tcol], at + ": column " + std::to_string(tcol + 1) + " 't_s'",
                 options);
  }
  if (r.v[kT].empty()) throw StreamError(source + ": no data rows after the header");
  return r;
}

// The rates and accelerations a log leaves out, derived (and noted), each inside its envelope.
void DeriveAbsent(Rows& r, const Columns& c, const std::vector<double>& psi,
                  const std::string& source, const CsvOptions& options, MotionStream& s) {
  const auto& specs = Specs();
  const auto& t = r.v[kT];
  const double w = options.derive_window_s;
  auto derive = [&](Quantity target, const std::vector<double>& from, const char* what) {
    if (c.column_of[target] >= 0) return;
    r.v[target] = Derivative(t, from, w);
    std::ostringstream note;
    note << specs[target].name << " derived from " << what
         << " by centred finite differences and a " << w << " s centred moving average";
    s.notes.push_back(note.str());
  };
  derive(kHeaveRate, r.v[kHeave], "heave");
  derive(kYawRate, psi, "heading");
  derive(kHeaveAcc, r.v[kHeaveRate], "heave rate");
  derive(kYawAcc, r.v[kYawRate], "yaw rate");
  // The deck's attitude: level where the log has none; a rate derived where it has the angle.
  for (const auto& [angle, rate] : {std::pair{kRoll, kRollRate}, std::pair{kPitch, kPitchRate}}) {
    if (c.column_of[angle] < 0) {
      if (c.column_of[rate] >= 0) {
        throw StreamError(source + ": column " + specs[rate].name + " without " +
                          specs[angle].name + ": a deck rate needs its angle");
      }
      r.v[angle].assign(t.size(), 0.0);
      r.v[rate].assign(t.size(), 0.0);
      continue;
    }
    derive(rate, r.v[angle], specs[angle].name);
  }
  // A derived rate or acceleration inside the envelope too (a jump in heave between two rows
  // 1 ms apart is a heave rate no reader accepts).
  for (const Quantity q : {kHeaveRate, kYawRate, kHeaveAcc, kYawAcc, kRollRate, kPitchRate}) {
    if (c.column_of[q] >= 0 || r.v[q].empty()) continue;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (std::abs(r.v[q][i]) <= specs[q].max_abs) continue;
      std::ostringstream msg;
      msg << source << ":" << r.line[i] << ": " << specs[q].name << " derived here is " << r.v[q][i]
          << " " << specs[q].units[0].name << "; at most " << specs[q].max_abs
          << " is allowed (failsafe.envelope): the log jumps";
      throw StreamError(msg.str());
    }
  }
}

// A log without positions: x and y dead-reckoned from surge, sway and heading (the trapezoidal
// rule over the rows, from 0 at the first), and noted; one of the two alone is refused.
void DeadReckon(Rows& r, const Columns& c, const std::vector<double>& psi,
                const std::string& source, MotionStream& s) {
  const bool x = c.column_of[kX] >= 0, y = c.column_of[kY] >= 0;
  if (x && y) return;
  if (x != y) {
    throw StreamError(source + ": column " + std::string(x ? "x" : "y") + " without " +
                      (x ? "y" : "x") +
                      ": give both horizontal positions, or neither (then "
                      "they are dead-reckoned from surge, sway and heading)");
  }
  const auto& t = r.v[kT];
  const auto& u = r.v[kSurge];
  const auto& v = r.v[kSway];
  std::vector<double>& X = r.v[kX];
  std::vector<double>& Y = r.v[kY];
  X.assign(t.size(), 0.0);
  Y.assign(t.size(), 0.0);
  auto vx = [&](std::size_t i) { return u[i] * std::cos(psi[i]) - v[i] * std::sin(psi[i]); };
  auto vy = [&](std::size_t i) { return u[i] * std::sin(psi[i]) + v[i] * std::cos(psi[i]); };
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double h = t[i] - t[i - 1];
    X[i] = X[i - 1] + 0.5 * h * (vx(i - 1) + vx(i));
    Y[i] = Y[i - 1] + 0.5 * h * (vy(i - 1) + vy(i));
    const double limit = Specs()[kX].max_abs;
    if (std::abs(X[i]) > limit || std::abs(Y[i]) > limit) {
      std::ostringstream msg;
      msg << source << ":" << r.line[i] << ": the position dead-reckoned here is (" << X[i] << ", "
          << Y[i] << ") m; at most " << limit
          << " m is allowed (failsafe.envelope): give x and y columns, or end the replay "
             "earlier (vessel.source.end_s)";
      throw StreamError(msg.str());
    }
  }
  s.notes.push_back(
      "x and y dead-reckoned from surge, sway and heading (the trapezoidal rule, from 0 at the "
      "first row)");
}

}  // namespace

MotionStream ParseMotionCsv(const std::string& text, const std::string& source,
                            const CsvOptions& options) {
  std::stringstream in(text);
  std::size_t line_no = 0;
  const Columns c = ReadHeader(in, source, line_no);
  Rows r = ReadRows(in, c, source, line_no, options);

  MotionStream s;
  s.source = source;
  const auto& v = r.v;
  const std::size_t n = v[kT].size();
  // Unwrap the heading across +-pi (one pass; the values are bounded, so the turns are few).
  std::vector<double> psi = v[kHeading];
  std::size_t beyond = 0;
  const int wraps = UnwrapAngles(psi, Specs()[kHeading].max_abs, &beyond);
  if (beyond < n) {
    throw StreamError(source + ":" + std::to_string(r.line[beyond]) + ": column " +
                      std::to_string(c.column_of[kHeading] + 1) +
                      ": the heading unwrapped across +-pi reaches " + std::to_string(psi[beyond]) +
                      " rad; at most 10000 rad is allowed (failsafe.envelope)");
  }
  if (wraps > 0)
    s.notes.push_back("heading unwrapped across +-pi at " + std::to_string(wraps) + " row(s)");
  DeriveAbsent(r, c, psi, source, options, s);
  DeadReckon(r, c, psi, source, s);
  s.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    MotionSample& m = s.samples[i];
    m.t_s = v[kT][i];
    m.x2_m = v[kX][i];
    m.y2_m = v[kY][i];
    m.roll_rad = v[kRoll][i];
    m.pitch_rad = v[kPitch][i];
    m.roll_rate_radps = v[kRollRate][i];
    m.pitch_rate_radps = v[kPitchRate][i];
    m.z2_m = v[kHeave][i];
    m.psi2_rad = psi[i];
    m.u2_mps = v[kSurge][i];
    m.v2_mps = v[kSway][i];
    m.w2_mps = v[kHeaveRate][i];
    m.r2_radps = v[kYawRate][i];
    m.heave_acc_mps2 = v[kHeaveAcc][i];
    m.yaw_acc_radps2 = v[kYawAcc][i];
  }
  return s;
}

MotionStream LoadMotionCsv(const std::string& path, const CsvOptions& options) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxCsvBytes) {
    throw StreamError(path + ": " + std::to_string(bytes) + " bytes is not allowed: at most " +
                      std::to_string(kMaxCsvBytes) + " bytes (1 GiB)");
  }
  std::ifstream in(path);
  if (!in) throw StreamError(path + ": cannot open the motion log");
  std::stringstream text;
  text << in.rdbuf();
  return ParseMotionCsv(text.str(), path, options);
}
}  // namespace shipland::vessels
