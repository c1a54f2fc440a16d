#include "strata/hal/linux/kernel_time.hpp"

namespace strata::hal::linux_backend {

namespace {

constexpr std::int64_t kNsPerSecond = 1000000000;
constexpr std::int64_t kNsPerMicrosecond = 1000;

std::int64_t read_clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

}  // namespace

core::Timestamp timestamp_from(const timespec& ts) {
  return core::Timestamp::from_ns(static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec);
}

core::Timestamp timestamp_from(const timeval& tv) {
  return core::Timestamp::from_ns(static_cast<std::int64_t>(tv.tv_sec) * kNsPerSecond +
                                  static_cast<std::int64_t>(tv.tv_usec) * kNsPerMicrosecond);
}

timespec to_timespec(core::Duration d) {
  const std::int64_t ns = d.ns > 0 ? d.ns : 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(ns % kNsPerSecond);
  return ts;
}

core::Timestamp monotonic_now() { return core::Timestamp::from_ns(read_clock_ns(CLOCK_MONOTONIC)); }

core::Timestamp monotonic_from_realtime(const timespec& realtime) {
  // Bracketing the realtime read with two monotonic reads halves the error of the offset.
  const std::int64_t mono_before_ns = read_clock_ns(CLOCK_MONOTONIC);
  const std::int64_t real_ns = read_clock_ns(CLOCK_REALTIME);
  const std::int64_t mono_after_ns = read_clock_ns(CLOCK_MONOTONIC);
  const std::int64_t mono_mid_ns = mono_before_ns + (mono_after_ns - mono_before_ns) / 2;
  const std::int64_t offset_ns = real_ns - mono_mid_ns;
  std::int64_t mono_ns = timestamp_from(realtime).ns - offset_ns;
  if (mono_ns > mono_after_ns) mono_ns = mono_after_ns;
  return core::Timestamp::from_ns(mono_ns);
}

}  // namespace strata::hal::linux_backend
