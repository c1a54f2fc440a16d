#pragma once
// Helpers for the plain-text benchmark files (relations, Freiburg logs): one record per line, fields
// separated by spaces or tabs, '#' starting a comment line. Offline tooling: allocates freely.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::estimator::eval {

// Walks the record lines of a text, skipping blank lines and comment lines.
class RecordLines {
 public:
  explicit RecordLines(std::string_view text) : rest_(text) {}
  // The next record's fields (a '\r' of a CRLF file separates like a space); false at the end.
  bool next(std::vector<std::string_view>& fields);
  // 1-based line number of the record last returned.
  std::size_t line() const { return line_; }

 private:
  std::string_view rest_;
  std::size_t line_ = 0;
};

// Empty when `token` is a finite number (stored in `value`), else what is wrong: "is not a number
// ('x')" or "is not finite ('nan')".
std::string parse_finite(std::string_view token, double& value);

// Stamps are limited to +-4e9 s (Unix time until 2096), so that the difference of any two, plus an
// offset, still fits int64 nanoseconds.
inline constexpr std::int64_t kMaxStampSeconds = 4'000'000'000LL;

// Plain decimal text ([+-]digits[.digits]) to nanoseconds without a double; digits past the ninth
// round half away from zero. False for other notations and beyond kMaxStampSeconds.
bool plain_decimal_ns(std::string_view token, std::int64_t& ns);

// Seconds to a Timestamp. Plain decimal text ([+-]digits[.digits]) is read exactly to the nanosecond, so
// stamps written with 6 or 9 decimals compare equal across files; digits past the ninth round half away
// from zero. Other notations go through a double. Empty on success, else what is wrong (also for
// |t| > 4e9 s, which keeps differences of stamps inside int64 nanoseconds).
std::string parse_seconds(std::string_view token, core::Timestamp& time);

// "12.345678900": the exact nanoseconds, for messages.
std::string format_seconds(core::Timestamp time);

// The whole file; errors read "<subject> <path>: open failed: ...".
core::InitResult<std::string> read_text_file(const std::string& path, const std::string& subject);

}  // namespace strata::estimator::eval
