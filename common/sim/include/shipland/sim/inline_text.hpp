// A short text held inside its object: what a step reports in words (a transition's cause)
// without allocating. Longer text is cut at kCapacity characters.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>

namespace shipland::sim {

class InlineText {
 public:
  static constexpr std::size_t kCapacity = 191;
  static constexpr std::size_t npos = std::string_view::npos;

  InlineText() = default;
  InlineText(const char* s) { assign(s); }         // NOLINT: as a string converts
  InlineText(std::string_view s) { assign(s); }    // NOLINT
  InlineText(const std::string& s) { assign(s); }  // NOLINT
  InlineText& operator=(const char* s) {
    assign(s);
    return *this;
  }
  InlineText& operator=(std::string_view s) {
    assign(s);
    return *this;
  }

  void assign(std::string_view s) {
    size_ = std::min(s.size(), kCapacity);
    std::copy_n(s.data(), size_, text_.data());
    text_[size_] = '\0';
  }
  InlineText& operator+=(std::string_view s) {
    const std::size_t n = std::min(s.size(), kCapacity - size_);
    std::copy_n(s.data(), n, text_.data() + size_);
    size_ += n;
    text_[size_] = '\0';
    return *this;
  }

  const char* c_str() const { return text_.data(); }
  std::string_view view() const { return {text_.data(), size_}; }
  std::string str() const { return std::string(view()); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t find(std::string_view s) const { return view().find(s); }

  friend bool operator==(const InlineText& a, std::string_view b) { return a.view() == b; }
  friend bool operator!=(const InlineText& a, std::string_view b) { return a.view() != b; }
  friend std::ostream& operator<<(std::ostream& o, const InlineText& t) { return o << t.view(); }

 private:
  std::array<char, kCapacity + 1> text_{};
  std::size_t size_ = 0;
};

}  // namespace shipland::sim
