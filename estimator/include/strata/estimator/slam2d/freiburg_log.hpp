#pragma once
// Readers for the plain-text export of the Freiburg 2D laser SLAM benchmark logs (ACES, FR079; the
// format is in ../shared/data/freiburg2d/README.md). Scan lines read
// "t angle_min angle_increment range_min range_max n r_0 ... r_(n-1)" and odometry lines
// "t x y theta vx wz" (seconds, radians, metres, m/s, rad/s); '#' starts a comment line. Errors name the
// file and line: "scan log <file>: line N: ..." and "odometry log <file>: line N: ...". Offline tool code
// (replay of benchmark logs): allocates freely.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"
#include "strata/estimator/slam2d/laser_scan.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"

namespace strata::estimator::slam2d {

struct FreiburgScanOptions {
  // Replaces every scan's angle_increment. The export assumes a 180 deg fan over the first to the last
  // beam (pi / (n - 1)); the benchmark's CARMEN notes say 1 deg resolution. Which one is right is not
  // known, so it is left to the caller.
  std::optional<float> angle_increment_rad;
};

class FreiburgScanLog {
 public:
  // Rejected: fewer than 7 fields or a count that is not n + 6, a value that is not a finite number,
  // n not a whole number from 1 to 100000, a negative range or range_min, range_max not above
  // range_min, a time not after the previous scan's, and a file without any scan. Readings at or
  // above range_max are kept as they are: they are the log's no-returns (FR079 writes 81.91 m).
  static core::InitResult<FreiburgScanLog> parse(std::string_view text, const std::string& source,
                                                 const FreiburgScanOptions& options = {});
  static core::InitResult<FreiburgScanLog> read(const std::string& path, const FreiburgScanOptions& options = {});

  std::size_t size() const { return scans_.size(); }
  // The exact stamp (nanoseconds), as the relations files use them.
  core::Timestamp time(std::size_t i) const { return scans_[i].time; }
  // Valid while this log lives; i < size().
  LaserScanView scan(std::size_t i) const;

 private:
  struct ScanRecord {
    core::Timestamp time;
    float angle_min_rad = 0.0F;
    float angle_increment_rad = 0.0F;
    float range_min_m = 0.0F;
    float range_max_m = 0.0F;
    std::size_t first_range = 0;  // into ranges_m_
    std::size_t range_count = 0;
  };
  std::vector<ScanRecord> scans_;
  std::vector<float> ranges_m_;  // every scan's readings, one after another
};

struct OdometryRecord {
  core::Timestamp time;
  Pose2d T_odom_robot;  // yaw as logged, in (-pi, pi]
  double vx_mps = 0.0;
  double wz_radps = 0.0;
};

class FreiburgOdometryLog {
 public:
  // Rejected: a line without exactly 6 numbers, a value that is not a finite number, a time before the
  // previous row's or equal to it with different values, and a file without any row. A row identical
  // to the one before it (ACES repeats t = 1380.22 s) is dropped and counted.
  static core::InitResult<FreiburgOdometryLog> parse(std::string_view text, const std::string& source);
  static core::InitResult<FreiburgOdometryLog> read(const std::string& path);

  // Strictly increasing in time.
  const std::vector<OdometryRecord>& records() const { return records_; }
  std::size_t duplicates_dropped() const { return duplicates_dropped_; }

  // T_odom_robot at `time`: a row's pose at its exact stamp, else the two bracketing rows interpolated,
  // linearly in x and y and along the shorter arc in yaw. Fails outside the first to the last stamp.
  core::InitResult<Pose2d> odometry_at(core::Timestamp time) const;

 private:
  std::string source_;
  std::vector<OdometryRecord> records_;
  std::size_t duplicates_dropped_ = 0;
};

}  // namespace strata::estimator::slam2d
