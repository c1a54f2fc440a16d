// Any bytes as a Freiburg benchmark scan log: scans whose views keep the reader's promises (n finite,
// non-negative ranges, a valid range interval, strictly increasing times) or a
// "scan log fuzz.scans.txt: ..." error, never a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "strata/estimator/slam2d/freiburg_log.hpp"

namespace s2 = strata::estimator::slam2d;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = s2::FreiburgScanLog::parse(text, "fuzz.scans.txt");
  if (!parsed.ok()) {
    if (parsed.error().message.rfind("scan log fuzz.scans.txt: ", 0) != 0) __builtin_trap();
    return 0;
  }
  const s2::FreiburgScanLog& log = parsed.value();
  if (log.size() == 0) __builtin_trap();
  for (std::size_t i = 0; i < log.size(); ++i) {
    const s2::LaserScanView scan = log.scan(i);
    if (scan.ranges_m.empty() || !std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad)) {
      __builtin_trap();
    }
    if (!(scan.range_min_m >= 0.0F) || !(scan.range_max_m > scan.range_min_m)) __builtin_trap();
    for (const float r : scan.ranges_m) {
      if (!std::isfinite(r) || r < 0.0F) __builtin_trap();
    }
    if (i > 0 && !(log.time(i) > log.time(i - 1))) __builtin_trap();
  }
  return 0;
}
