#include "shipland/core/state_io.hpp"

namespace shipland::core {

void StateWriter::Put(const std::string& s) {
  Put(static_cast<std::uint64_t>(s.size()));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
}

void StateWriter::Put(const Eigen::VectorXd& v) {
  Put(static_cast<std::uint64_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) Put(v[i]);
}

const std::uint8_t* StateReader::Take(std::size_t n, const char* what) {
  if (size_ - at_ < n) {
    throw StateError("the state ends at byte " + std::to_string(size_) + " while reading " + what +
                     " (" + std::to_string(n) + " bytes at byte " + std::to_string(at_) + ")");
  }
  const std::uint8_t* p = data_ + at_;
  at_ += n;
  return p;
}

std::size_t StateReader::Count(const char* what, std::size_t element_size) {
  const auto n = Get<std::uint64_t>(what);
  if (element_size > 0 && n > (size_ - at_) / element_size) {
    throw StateError(std::string(what) + ": " + std::to_string(n) + " elements at byte " +
                     std::to_string(at_) + ", more than the " + std::to_string(size_ - at_) +
                     " bytes left can hold");
  }
  return static_cast<std::size_t>(n);
}

std::string StateReader::String(const char* what) {
  const std::size_t n = Count(what, 1);
  const auto* p = Take(n, what);
  return std::string(reinterpret_cast<const char*>(p), n);
}

bool StateReader::Bool(const char* what) {
  const std::size_t at = at_;
  const std::uint8_t b = *Take(1, what);
  if (b > 1) {
    throw StateError(std::string(what) + " = " + std::to_string(b) + " at byte " +
                     std::to_string(at) + " (a flag is 0 or 1)");
  }
  return b == 1;
}

void StateReader::Get(Eigen::VectorXd& v, const char* what) {
  v.resize(static_cast<Eigen::Index>(Count(what, sizeof(double))));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = Get<double>(what);
}

void StateReader::Expect(const char* part) {
  const std::size_t at = at_;
  std::string got;
  try {
    got = String(part);
  } catch (const StateError&) {
    throw StateError(std::string("the state has no part ") + part + " at byte " +
                     std::to_string(at));
  }
  if (got != part) {
    throw StateError("the state has part '" + got.substr(0, 40) + "' at byte " +
                     std::to_string(at) + " where " + part + " belongs (another layout)");
  }
}

void StateReader::End() const {
  if (at_ != size_) {
    throw StateError("the state has " + std::to_string(size_ - at_) +
                     " bytes more than this build reads (at byte " + std::to_string(at_) + ")");
  }
}

}  // namespace shipland::core
