// The state of a role as bytes, for a restarted process that rejoins as the standby: the active
// instance saves its role after a step (StateWriter), the rejoining one restores it
// (StateReader) and goes on from the next step as if it had run from step 0. Values are
// stored as their bytes (a double keeps every bit), so that a lockstep run restored from a
// state computes what the saved role would have; the two processes run the same build
// (dds/state_transfer.hpp refuses another version).
#pragma once

#include <cstdint>
#include <cstring>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "shipland/core/types.hpp"

namespace shipland::core {

// A state that does not parse: too short, too long, or a value out of range. what() says
// where (the byte offset and what was being read).
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  // A value whose bytes are the whole of it (numbers, and structs of numbers alone).
  template <typename T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "Put: bytes only");
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void Put(const std::string& s);
  template <typename T>
  void Put(const std::vector<T>& v) {
    Put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) Put(x);
  }
  template <typename T>
  void Put(const std::deque<T>& v) {
    Put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) Put(x);
  }
  void Put(const Eigen::VectorXd& v);
  template <int R, int C>
  void Put(const Eigen::Matrix<double, R, C>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) Put(m.data()[i]);
  }
  // A tag before each part, so that a state of another layout fails where it differs.
  void Tag(const char* part) { Put(std::string(part)); }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  // Empty again, keeping the capacity: a writer used for every save allocates nothing once it
  // has held the largest.
  void Clear() { bytes_.clear(); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class StateReader {
 public:
  StateReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  explicit StateReader(const std::vector<std::uint8_t>& v) : StateReader(v.data(), v.size()) {}

  template <typename T>
  T Get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>, "Get: bytes only");
    if constexpr (std::is_same_v<T, bool>) return Bool(what);  // a byte other than 0, 1 is no bool
    T v;
    std::memcpy(&v, Take(sizeof(T), what), sizeof(T));
    return v;
  }
  template <typename T>
  void Get(T& v, const char* what) {
    v = Get<T>(what);
  }
  std::string String(const char* what);
  template <typename T>
  void Get(std::vector<T>& v, const char* what) {
    v.resize(Count(what, sizeof(T)));
    for (auto& x : v) x = Get<T>(what);
  }
  template <typename T>
  void Get(std::deque<T>& v, const char* what) {
    v.resize(Count(what, sizeof(T)));
    for (auto& x : v) x = Get<T>(what);
  }
  void Get(Eigen::VectorXd& v, const char* what);
  template <int R, int C>
  void Get(Eigen::Matrix<double, R, C>& m, const char* what) {
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = Get<double>(what);
  }
  bool Bool(const char* what);
  // The tag Tag wrote, or StateError.
  void Expect(const char* part);
  // The whole state was read, or StateError.
  void End() const;

 private:
  const std::uint8_t* Take(std::size_t n, const char* what);
  // An element count that the bytes left can hold.
  std::size_t Count(const char* what, std::size_t element_size);
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace shipland::core
