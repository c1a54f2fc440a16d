#include "strata/estimator/eval/text_records.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace strata::estimator::eval {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

bool plain_decimal_ns(std::string_view token, std::int64_t& ns) {
  std::size_t i = 0;
  const bool negative = !token.empty() && token[0] == '-';
  if (!token.empty() && (token[0] == '+' || token[0] == '-')) ++i;
  std::int64_t whole = 0;
  std::size_t digits = 0;
  for (; i < token.size() && token[i] >= '0' && token[i] <= '9'; ++i, ++digits) {
    if (whole > kMaxStampSeconds) return false;
    whole = whole * 10 + (token[i] - '0');
  }
  std::int64_t frac = 0;
  std::size_t frac_digits = 0;
  bool round_up = false;
  if (i < token.size() && token[i] == '.') {
    for (++i; i < token.size() && token[i] >= '0' && token[i] <= '9'; ++i, ++frac_digits) {
      if (frac_digits < 9) frac = frac * 10 + (token[i] - '0');
      else if (frac_digits == 9) round_up = token[i] >= '5';
    }
  }
  if (i != token.size() || digits + frac_digits == 0 || whole > kMaxStampSeconds) return false;
  for (std::size_t d = frac_digits; d < 9; ++d) frac *= 10;
  ns = whole * 1'000'000'000LL + frac + (round_up ? 1 : 0);
  if (negative) ns = -ns;
  return true;
}

bool RecordLines::next(std::vector<std::string_view>& fields) {
  while (!rest_.empty()) {
    const std::size_t end = rest_.find('\n');
    const std::string_view line = rest_.substr(0, end);
    rest_ = end == std::string_view::npos ? std::string_view{} : rest_.substr(end + 1);
    ++line_;
    fields.clear();
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_blank(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      if (i > start) fields.push_back(line.substr(start, i - start));
    }
    if (!fields.empty() && fields.front().front() != '#') return true;
  }
  fields.clear();
  return false;
}

std::string parse_finite(std::string_view token, double& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc{} || ptr != end) return "is not a number ('" + std::string(token) + "')";
  if (!std::isfinite(value)) return "is not finite ('" + std::string(token) + "')";
  return {};
}

std::string parse_seconds(std::string_view token, core::Timestamp& time) {
  std::int64_t ns = 0;
  if (plain_decimal_ns(token, ns)) {
    time = core::Timestamp::from_ns(ns);
    return {};
  }
  double seconds = 0.0;
  std::string problem = parse_finite(token, seconds);
  if (!problem.empty()) return problem;
  if (std::fabs(seconds) > static_cast<double>(kMaxStampSeconds)) {
    return "is out of range ('" + std::string(token) + "', at most 4e9 s either way)";
  }
  time = core::Timestamp::from_seconds(seconds);
  return {};
}

std::string format_seconds(core::Timestamp time) {
  const std::uint64_t magnitude =
      time.ns < 0 ? 0 - static_cast<std::uint64_t>(time.ns) : static_cast<std::uint64_t>(time.ns);
  char text[48];
  std::snprintf(text, sizeof text, "%s%llu.%09llu", time.ns < 0 ? "-" : "",
                static_cast<unsigned long long>(magnitude / 1'000'000'000ULL),
                static_cast<unsigned long long>(magnitude % 1'000'000'000ULL));
  return text;
}

core::InitResult<std::string> read_text_file(const std::string& path, const std::string& subject) {
  const std::string who = subject + " " + path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return core::InitError{core::ErrorCode::invalid_argument, who + ": is a directory, not a file"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::os_error(who, "open", errno, core::ErrorCode::not_found);
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) return core::os_error(who, "read", errno);
  return content.str();
}

}  // namespace strata::estimator::eval
