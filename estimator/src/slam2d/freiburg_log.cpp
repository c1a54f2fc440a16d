#include "strata/estimator/slam2d/freiburg_log.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <span>

#include "strata/estimator/eval/text_records.hpp"

namespace strata::estimator::slam2d {

namespace {

using eval::format_seconds;
using eval::parse_finite;
using eval::parse_seconds;

constexpr std::size_t kScanHeaderFields = 6;
constexpr std::size_t kMaxBeams = 100'000;  // far above any 2D laser; bounds what one line can claim
constexpr std::array<const char*, kScanHeaderFields> kScanColumns = {
    "t", "angle_min", "angle_increment", "range_min", "range_max", "n"};
constexpr std::array<const char*, 6> kOdometryColumns = {"t", "x", "y", "theta", "vx", "wz"};

core::InitError line_error(const char* subject, const std::string& source, std::size_t line, const std::string& what) {
  return core::InitError{core::ErrorCode::corrupt_data,
                         std::string(subject) + " " + source + ": line " + std::to_string(line) + ": " + what};
}

// Empty when `token` is a finite number that a float holds (stored in `value`), else what is wrong.
std::string parse_float(std::string_view token, float& value) {
  double wide = 0.0;
  std::string problem = parse_finite(token, wide);
  if (!problem.empty()) return problem;
  if (std::fabs(wide) > static_cast<double>(std::numeric_limits<float>::max())) {
    return "is out of range ('" + std::string(token) + "')";
  }
  value = static_cast<float>(wide);
  return {};
}

}  // namespace

core::InitResult<FreiburgScanLog> FreiburgScanLog::parse(std::string_view text, const std::string& source,
                                                         const FreiburgScanOptions& options) {
  constexpr const char* kSubject = "scan log";
  FreiburgScanLog log;
  eval::RecordLines lines(text);
  std::vector<std::string_view> fields;
  std::size_t previous_line = 0;
  while (lines.next(fields)) {
    const std::size_t line = lines.line();
    if (fields.size() <= kScanHeaderFields) {
      return line_error(kSubject, source, line,
                        "expected t angle_min angle_increment range_min range_max n and n ranges, found " +
                            std::to_string(fields.size()) + " fields");
    }
    ScanRecord scan;
    std::string problem = parse_seconds(fields[0], scan.time);
    if (!problem.empty()) problem = "t " + problem;
    std::array<float*, 4> header = {&scan.angle_min_rad, &scan.angle_increment_rad, &scan.range_min_m,
                                    &scan.range_max_m};
    for (std::size_t k = 0; k < header.size() && problem.empty(); ++k) {
      problem = parse_float(fields[k + 1], *header[k]);
      if (!problem.empty()) problem = std::string(kScanColumns[k + 1]) + " " + problem;
    }
    if (!problem.empty()) return line_error(kSubject, source, line, problem);
    const std::string_view n_text = fields[5];
    std::size_t n = 0;
    const auto [ptr, ec] = std::from_chars(n_text.data(), n_text.data() + n_text.size(), n);
    if (ec != std::errc{} || ptr != n_text.data() + n_text.size() || n == 0 || n > kMaxBeams) {
      return line_error(kSubject, source, line,
                        "n must be a whole number of beams from 1 to 100000, got '" + std::string(n_text) + "'");
    }
    if (fields.size() - kScanHeaderFields != n) {
      return line_error(kSubject, source, line,
                        "n is " + std::to_string(n) + " but the line has " +
                            std::to_string(fields.size() - kScanHeaderFields) + " ranges");
    }
    if (scan.range_min_m < 0.0F || !(scan.range_max_m > scan.range_min_m)) {
      return line_error(kSubject, source, line,
                        "range_min must be >= 0 and range_max above it, got " + std::string(fields[3]) + " and " +
                            std::string(fields[4]));
    }
    if (!log.scans_.empty() && scan.time <= log.scans_.back().time) {
      return line_error(kSubject, source, line,
                        "t " + std::string(fields[0]) + " is not after the previous scan's (" +
                            format_seconds(log.scans_.back().time) + " on line " + std::to_string(previous_line) +
                            ")");
    }
    if (options.angle_increment_rad) scan.angle_increment_rad = *options.angle_increment_rad;
    scan.first_range = log.ranges_m_.size();
    scan.range_count = n;
    for (std::size_t i = 0; i < n; ++i) {
      float range_m = 0.0F;
      problem = parse_float(fields[kScanHeaderFields + i], range_m);
      if (problem.empty() && range_m < 0.0F) problem = "is negative ('" + std::string(fields[kScanHeaderFields + i]) + "')";
      if (!problem.empty()) return line_error(kSubject, source, line, "range " + std::to_string(i) + " " + problem);
      log.ranges_m_.push_back(range_m);
    }
    log.scans_.push_back(scan);
    previous_line = line;
  }
  if (log.scans_.empty()) {
    return core::InitError{core::ErrorCode::corrupt_data, std::string(kSubject) + " " + source + ": no scans in the file"};
  }
  return log;
}

core::InitResult<FreiburgScanLog> FreiburgScanLog::read(const std::string& path, const FreiburgScanOptions& options) {
  STRATA_TRY(text, eval::read_text_file(path, "scan log"));
  return parse(text, path, options);
}

LaserScanView FreiburgScanLog::scan(std::size_t i) const {
  const ScanRecord& s = scans_[i];
  return LaserScanView{s.time.to_seconds(),
                       s.angle_min_rad,
                       s.angle_increment_rad,
                       s.range_min_m,
                       s.range_max_m,
                       std::span<const float>(ranges_m_).subspan(s.first_range, s.range_count)};
}

core::InitResult<FreiburgOdometryLog> FreiburgOdometryLog::parse(std::string_view text, const std::string& source) {
  constexpr const char* kSubject = "odometry log";
  FreiburgOdometryLog log;
  log.source_ = source;
  eval::RecordLines lines(text);
  std::vector<std::string_view> fields;
  std::size_t previous_line = 0;
  while (lines.next(fields)) {
    const std::size_t line = lines.line();
    if (fields.size() != kOdometryColumns.size()) {
      return line_error(kSubject, source, line,
                        "expected 6 numbers (t x y theta vx wz), found " + std::to_string(fields.size()));
    }
    OdometryRecord row;
    std::string problem = parse_seconds(fields[0], row.time);
    std::array<double*, 5> values = {&row.T_odom_robot.x_m, &row.T_odom_robot.y_m, &row.T_odom_robot.yaw_rad,
                                     &row.vx_mps, &row.wz_radps};
    if (!problem.empty()) problem = "t " + problem;
    for (std::size_t k = 0; k < values.size() && problem.empty(); ++k) {
      problem = parse_finite(fields[k + 1], *values[k]);
      if (!problem.empty()) problem = std::string(kOdometryColumns[k + 1]) + " " + problem;
    }
    if (!problem.empty()) return line_error(kSubject, source, line, problem);
    if (!log.records_.empty() && row.time <= log.records_.back().time) {
      const OdometryRecord& last = log.records_.back();
      const bool identical = row.time == last.time && row.T_odom_robot.x_m == last.T_odom_robot.x_m &&
                             row.T_odom_robot.y_m == last.T_odom_robot.y_m &&
                             row.T_odom_robot.yaw_rad == last.T_odom_robot.yaw_rad && row.vx_mps == last.vx_mps &&
                             row.wz_radps == last.wz_radps;
      if (identical) {
        ++log.duplicates_dropped_;
        continue;
      }
      return line_error(kSubject, source, line,
                        "t " + std::string(fields[0]) +
                            (row.time == last.time ? " repeats the time of line " : " is before the time of line ") +
                            std::to_string(previous_line) + " (" + format_seconds(last.time) + ")" +
                            (row.time == last.time ? " with different values" : ""));
    }
    log.records_.push_back(row);
    previous_line = line;
  }
  if (log.records_.empty()) {
    return core::InitError{core::ErrorCode::corrupt_data, std::string(kSubject) + " " + source + ": no rows in the file"};
  }
  return log;
}

core::InitResult<FreiburgOdometryLog> FreiburgOdometryLog::read(const std::string& path) {
  STRATA_TRY(text, eval::read_text_file(path, "odometry log"));
  return parse(text, path);
}

core::InitResult<Pose2d> FreiburgOdometryLog::odometry_at(core::Timestamp time) const {
  if (records_.empty() || time < records_.front().time || time > records_.back().time) {
    return core::InitError{core::ErrorCode::out_of_range,
                           "odometry log " + source_ + ": time " + format_seconds(time) + " s is outside the log (" +
                               (records_.empty() ? std::string("empty")
                                                 : format_seconds(records_.front().time) + " to " +
                                                       format_seconds(records_.back().time) + " s") +
                               ")"};
  }
  const auto after = std::lower_bound(records_.begin(), records_.end(), time,
                                      [](const OdometryRecord& r, core::Timestamp t) { return r.time < t; });
  if (after->time == time) return after->T_odom_robot;
  const Pose2d& a = (after - 1)->T_odom_robot;
  const Pose2d& b = after->T_odom_robot;
  const double factor = static_cast<double>((time - (after - 1)->time).ns) /
                        static_cast<double>((after->time - (after - 1)->time).ns);
  return Pose2d{a.x_m + factor * (b.x_m - a.x_m), a.y_m + factor * (b.y_m - a.y_m),
                wrap_angle_rad(a.yaw_rad + factor * wrap_angle_rad(b.yaw_rad - a.yaw_rad))};
}

}  // namespace strata::estimator::slam2d
