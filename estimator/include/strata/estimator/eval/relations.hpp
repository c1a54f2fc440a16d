#pragma once
// The relation-based accuracy metric of Kuemmerle et al. 2009 ("On measuring the accuracy of SLAM
// algorithms", Autonomous Robots 27(4)) as Cartographer's compute_relations_metrics evaluates it. A
// relation is the reference motion T_1_2 of the robot from t1 to t2. With the estimate's poses P1, P2
// at those times, error = (P1^-1 P2) T_1_2^-1; its translation norm e_t (m) and rotation angle e_r
// (deg) give four series e_t, e_t^2, e_r, e_r^2, each reported as mean and sample standard deviation.
// Every relation counts (no outlier rejection); relations the estimate does not cover are skipped and
// counted. Offline tooling: allocates freely.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/math/so3.hpp"

namespace strata::estimator::eval {

struct Relation {
  core::Timestamp t1;
  core::Timestamp t2;
  // T_1_2: the robot at t2 in the robot frame at t1.
  Vec3 p_1_2_m = Vec3::Zero();
  Quat q_1_2 = Quat::Identity();
};

using Relations = std::vector<Relation>;

// Parses the benchmark's ".relations" text, one relation per line: "t1 t2 x y z roll pitch yaw"
// (seconds, metres, radians; rotation yaw * pitch * roll about z, y, x). Errors read
// "relations <source>: line N: <what was wrong>": a line without exactly 8 numbers, a value that is
// not a finite number, a time beyond +-4e9 s, and a file without any relation. Times in plain
// decimal notation are exact to the nanosecond, so they match the stamps of a TUM estimate exactly.
core::InitResult<Relations> parse_relations(std::string_view text, const std::string& source);
core::InitResult<Relations> read_relations(const std::string& path);

// The pose at `time`: a pose with exactly that stamp as it is, else the two bracketing poses
// interpolated, linearly in position and by slerp (the shorter arc) in attitude. Nothing outside
// [first, last] stamp.
std::optional<StampedPose> pose_at(const Trajectory& trajectory, core::Timestamp time);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (divides by N - 1); 0 for a single value
};

// Empty input gives zeros.
MeanStd mean_and_sample_std(const std::vector<double>& values);

struct RelationError {
  std::size_t relation = 0;  // index into the relations
  Vec3 p_error_m = Vec3::Zero();
  Quat q_error = Quat::Identity();
  double translation_m = 0.0;  // |p_error|
  double rotation_rad = 0.0;   // angle of q_error, in [0, pi]
};

struct RelationsMetric {
  std::size_t used = 0;
  std::size_t skipped = 0;  // t1 or t2 outside the estimate's time span
  MeanStd translation_m;
  MeanStd translation_squared_m2;
  MeanStd rotation_deg;
  MeanStd rotation_squared_deg2;
  std::vector<RelationError> errors;  // one per used relation, in file order
};

// Fails when the estimate covers none of the relations.
core::InitResult<RelationsMetric> compute_relations_metric(const Trajectory& estimate, const Relations& relations);

}  // namespace strata::estimator::eval
