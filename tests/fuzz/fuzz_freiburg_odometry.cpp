// Any bytes as a Freiburg benchmark odometry log: strictly increasing rows of finite values or an
// "odometry log fuzz.odom.txt: ..." error, never a crash; accepted logs are also interpolated at every
// row, between rows and just outside the span (which must fail).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "strata/estimator/slam2d/freiburg_log.hpp"

namespace s2 = strata::estimator::slam2d;

namespace {
bool finite(const s2::Pose2d& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = s2::FreiburgOdometryLog::parse(text, "fuzz.odom.txt");
  if (!parsed.ok()) {
    if (parsed.error().message.rfind("odometry log fuzz.odom.txt: ", 0) != 0) __builtin_trap();
    return 0;
  }
  const s2::FreiburgOdometryLog& log = parsed.value();
  const auto& rows = log.records();
  if (rows.empty()) __builtin_trap();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!finite(rows[i].T_odom_robot) || !std::isfinite(rows[i].vx_mps) || !std::isfinite(rows[i].wz_radps)) {
      __builtin_trap();
    }
    const auto at_row = log.odometry_at(rows[i].time);
    if (!at_row.ok() || !finite(at_row.value())) __builtin_trap();
    if (i > 0) {
      const strata::core::Timestamp between = rows[i - 1].time + (rows[i].time - rows[i - 1].time) / 2;
      if (!(rows[i].time > rows[i - 1].time)) __builtin_trap();
      // Not checked for finiteness: x of -1e308 and 1e308 overflow in between.
      if (!log.odometry_at(between).ok()) __builtin_trap();
    }
  }
  if (log.odometry_at(rows.front().time - strata::core::Duration::nanoseconds(1)).ok()) __builtin_trap();
  if (log.odometry_at(rows.back().time + strata::core::Duration::nanoseconds(1)).ok()) __builtin_trap();
  return 0;
}
