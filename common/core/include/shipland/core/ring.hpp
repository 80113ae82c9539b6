// A queue of fixed capacity, its storage allocated once at construction: what a delivering
// thread keeps and hands the stepping thread (a trigger's backlog, a standby's kept steps)
// without allocating in the step. Full, a push gives the oldest up.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace shipland::core {

template <typename T>
class Ring {
 public:
  explicit Ring(std::size_t capacity = 1) : slots_(capacity > 0 ? capacity : 1) {}

  std::size_t capacity() const { return slots_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }
  // The i-th oldest (i < size()).
  const T& operator[](std::size_t i) const { return slots_[(head_ + i) % slots_.size()]; }
  const T& front() const { return (*this)[0]; }
  const T& back() const { return (*this)[size_ - 1]; }

  // Appends v; false where the ring was full and its oldest was given up for it.
  bool push_back(const T& v) {
    if (full()) {
      slots_[head_] = v;
      head_ = (head_ + 1) % slots_.size();
      return false;
    }
    slots_[(head_ + size_++) % slots_.size()] = v;
    return true;
  }
  void pop_front() {
    if (empty()) return;
    head_ = (head_ + 1) % slots_.size();
    --size_;
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }
  // Exchanges the contents and storage of two rings (nothing is copied or allocated).
  void swap(Ring& other) noexcept {
    slots_.swap(other.slots_);
    std::swap(head_, other.head_);
    std::swap(size_, other.size_);
  }

 private:
  std::vector<T> slots_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace shipland::core
