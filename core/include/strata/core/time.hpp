#pragma once
// One time type for the whole of Strata: signed 64-bit nanoseconds on a monotonic clock.
// Duration and Timestamp are distinct types so that "a point in time" and "a span of time" cannot be
// mixed up; both are trivially copyable and cost one int64.
#include <cstdint>
#include <compare>

namespace strata::core {

struct Duration {
  std::int64_t ns = 0;

  static constexpr Duration nanoseconds(std::int64_t v) { return {v}; }
  static constexpr Duration microseconds(std::int64_t v) { return {v * 1000}; }
  static constexpr Duration milliseconds(std::int64_t v) { return {v * 1000000}; }
  static constexpr Duration seconds(std::int64_t v) { return {v * 1000000000}; }
  // Rounds to the nearest nanosecond.
  static constexpr Duration from_seconds(double s) {
    const double scaled = s * 1e9;
    return {static_cast<std::int64_t>(scaled < 0 ? scaled - 0.5 : scaled + 0.5)};
  }

  constexpr double to_seconds() const { return static_cast<double>(ns) * 1e-9; }
  constexpr double to_milliseconds() const { return static_cast<double>(ns) * 1e-6; }
  constexpr double to_microseconds() const { return static_cast<double>(ns) * 1e-3; }

  constexpr auto operator<=>(const Duration&) const = default;
  constexpr Duration operator+(Duration o) const { return {ns + o.ns}; }
  constexpr Duration operator-(Duration o) const { return {ns - o.ns}; }
  constexpr Duration operator-() const { return {-ns}; }
  constexpr Duration operator*(std::int64_t k) const { return {ns * k}; }
  constexpr Duration operator/(std::int64_t k) const { return {ns / k}; }
  constexpr Duration& operator+=(Duration o) { ns += o.ns; return *this; }
  constexpr Duration& operator-=(Duration o) { ns -= o.ns; return *this; }
};

struct Timestamp {
  std::int64_t ns = 0;

  static constexpr Timestamp from_ns(std::int64_t v) { return {v}; }
  static constexpr Timestamp from_seconds(double s) { return {Duration::from_seconds(s).ns}; }
  constexpr double to_seconds() const { return static_cast<double>(ns) * 1e-9; }

  constexpr auto operator<=>(const Timestamp&) const = default;
  constexpr Timestamp operator+(Duration d) const { return {ns + d.ns}; }
  constexpr Timestamp operator-(Duration d) const { return {ns - d.ns}; }
  constexpr Duration operator-(Timestamp o) const { return {ns - o.ns}; }
  constexpr Timestamp& operator+=(Duration d) { ns += d.ns; return *this; }
};

namespace literals {
constexpr Duration operator""_ns(unsigned long long v) { return Duration::nanoseconds(static_cast<std::int64_t>(v)); }
constexpr Duration operator""_us(unsigned long long v) { return Duration::microseconds(static_cast<std::int64_t>(v)); }
constexpr Duration operator""_ms(unsigned long long v) { return Duration::milliseconds(static_cast<std::int64_t>(v)); }
constexpr Duration operator""_s(unsigned long long v) { return Duration::seconds(static_cast<std::int64_t>(v)); }
}  // namespace literals

}  // namespace strata::core
