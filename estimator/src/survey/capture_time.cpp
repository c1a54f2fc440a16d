#include "strata/estimator/survey/capture_time.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace strata::estimator::survey {

namespace {

// `count` decimal digits at text[pos], advancing pos; nothing if any is not a digit.
std::optional<int> digits(std::string_view text, std::size_t& pos, std::size_t count) {
  if (pos + count > text.size()) return std::nullopt;
  int v = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const char c = text[pos + i];
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  pos += count;
  return v;
}

bool expect(std::string_view text, std::size_t& pos, char c) {
  if (pos >= text.size() || text[pos] != c) return false;
  ++pos;
  return true;
}

std::optional<std::int64_t> days_since_epoch(int year, int month, int day) {
  using namespace std::chrono;
  const year_month_day ymd{std::chrono::year{year}, std::chrono::month{static_cast<unsigned>(month)},
                           std::chrono::day{static_cast<unsigned>(day)}};
  // Year 0 is what cameras without a set clock write ("0000:00:00 00:00:00"); beyond 2200 the time in
  // nanoseconds would overflow int64 (its end is in 2262), and no camera means it.
  if (year < 1900 || year > 2200 || !ymd.ok()) return std::nullopt;
  return sys_days{ymd}.time_since_epoch().count();
}

std::optional<core::Timestamp> civil(int year, int month, int day, int hour, int minute, int second, std::int64_t ns) {
  if (hour > 23 || minute > 59 || second > 60) return std::nullopt;  // 60: a leap second as written
  const auto days = days_since_epoch(year, month, day);
  if (!days) return std::nullopt;
  const std::int64_t s = *days * 86400 + hour * 3600 + minute * 60 + second;
  return core::Timestamp::from_ns(s * 1000000000 + ns);
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return s;
}

}  // namespace

std::optional<core::Timestamp> parse_exif_datetime(std::string_view text) {
  text = trimmed(text);
  std::size_t p = 0;
  const auto y = digits(text, p, 4);
  if (!y || !expect(text, p, ':')) return std::nullopt;
  const auto mo = digits(text, p, 2);
  if (!mo || !expect(text, p, ':')) return std::nullopt;
  const auto d = digits(text, p, 2);
  if (!d || !expect(text, p, ' ')) return std::nullopt;
  const auto h = digits(text, p, 2);
  if (!h || !expect(text, p, ':')) return std::nullopt;
  const auto mi = digits(text, p, 2);
  if (!mi || !expect(text, p, ':')) return std::nullopt;
  const auto s = digits(text, p, 2);
  if (!s || p != text.size()) return std::nullopt;
  return civil(*y, *mo, *d, *h, *mi, *s, 0);
}

std::optional<core::Timestamp> parse_xmp_datetime(std::string_view text) {
  text = trimmed(text);
  std::size_t p = 0;
  const auto y = digits(text, p, 4);
  if (!y || !expect(text, p, '-')) return std::nullopt;
  const auto mo = digits(text, p, 2);
  if (!mo || !expect(text, p, '-')) return std::nullopt;
  const auto d = digits(text, p, 2);
  if (!d || !expect(text, p, 'T')) return std::nullopt;
  const auto h = digits(text, p, 2);
  if (!h || !expect(text, p, ':')) return std::nullopt;
  const auto mi = digits(text, p, 2);
  if (!mi || !expect(text, p, ':')) return std::nullopt;
  const auto s = digits(text, p, 2);
  if (!s) return std::nullopt;
  std::int64_t ns = 0;
  if (p < text.size() && text[p] == '.') {
    ++p;
    std::int64_t scale = 100000000;
    std::size_t n = 0;
    while (p < text.size() && text[p] >= '0' && text[p] <= '9') {
      ns += (text[p] - '0') * scale;
      scale /= 10;
      ++p;
      ++n;
    }
    if (n == 0) return std::nullopt;
  }
  std::int64_t offset_s = 0;
  if (p < text.size() && text[p] == 'Z') {
    ++p;
  } else if (p < text.size() && (text[p] == '+' || text[p] == '-')) {
    const int sign = text[p] == '-' ? -1 : 1;
    ++p;
    const auto oh = digits(text, p, 2);
    if (!oh || !expect(text, p, ':')) return std::nullopt;
    const auto om = digits(text, p, 2);
    if (!om || *oh > 23 || *om > 59) return std::nullopt;
    offset_s = sign * (*oh * 3600 + *om * 60);
  }
  if (p != text.size()) return std::nullopt;
  const auto local = civil(*y, *mo, *d, *h, *mi, *s, ns);
  if (!local) return std::nullopt;
  return *local - core::Duration::seconds(offset_s);
}

std::optional<core::Timestamp> gps_datetime(std::string_view date, double hours, double minutes, double seconds) {
  date = trimmed(date);
  std::size_t p = 0;
  const auto y = digits(date, p, 4);
  if (!y || !expect(date, p, ':')) return std::nullopt;
  const auto mo = digits(date, p, 2);
  if (!mo || !expect(date, p, ':')) return std::nullopt;
  const auto d = digits(date, p, 2);
  if (!d || p != date.size()) return std::nullopt;
  if (!(hours >= 0.0 && hours < 24.0 && minutes >= 0.0 && minutes < 60.0 && seconds >= 0.0 && seconds < 61.0))
    return std::nullopt;
  const auto midnight = civil(*y, *mo, *d, 0, 0, 0, 0);
  if (!midnight) return std::nullopt;
  return *midnight + core::Duration::from_seconds(hours * 3600.0 + minutes * 60.0 + seconds);
}

std::string format_exif_datetime(core::Timestamp t) {
  using namespace std::chrono;
  const std::int64_t s = t.ns >= 0 ? t.ns / 1000000000 : (t.ns - 999999999) / 1000000000;
  const std::int64_t day = s >= 0 ? s / 86400 : (s - 86399) / 86400;
  const std::int64_t in_day = s - day * 86400;
  const year_month_day ymd{sys_days{days{day}}};
  char text[32];
  std::snprintf(text, sizeof text, "%04d:%02u:%02u %02d:%02d:%02d", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()), static_cast<int>(in_day / 3600),
                static_cast<int>(in_day / 60 % 60), static_cast<int>(in_day % 60));
  return text;
}

}  // namespace strata::estimator::survey
