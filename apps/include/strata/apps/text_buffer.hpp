#pragma once
// printf-style appending into a fixed buffer: for lines built on the real-time path (no allocation).
// Output past the end is cut and remembered, never written out of bounds.
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <string_view>

namespace strata::apps {

template <std::size_t N>
class TextBuffer {
 public:
  __attribute__((format(printf, 2, 3))) void append(const char* format, ...) {
    if (length_ + 1 >= N) {
      truncated_ = true;
      return;
    }
    va_list args;
    va_start(args, format);
    const int written = std::vsnprintf(data_ + length_, N - length_, format, args);
    va_end(args);
    if (written < 0) return;
    if (static_cast<std::size_t>(written) >= N - length_) {
      length_ = N - 1;
      truncated_ = true;
    } else {
      length_ += static_cast<std::size_t>(written);
    }
  }
  void clear() {
    length_ = 0;
    data_[0] = '\0';
    truncated_ = false;
  }
  const char* c_str() const { return data_; }
  std::size_t size() const { return length_; }
  std::string_view view() const { return {data_, length_}; }
  bool truncated() const { return truncated_; }

 private:
  char data_[N] = {};
  std::size_t length_ = 0;
  bool truncated_ = false;
};

}  // namespace strata::apps
