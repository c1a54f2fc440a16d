#include "strata/estimator/eval/relations.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "strata/estimator/eval/text_records.hpp"

namespace strata::estimator::eval {

namespace {

constexpr std::array<const char*, 8> kColumnNames = {"t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"};
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

core::InitError line_error(const std::string& source, std::size_t line, const std::string& what) {
  return core::InitError{core::ErrorCode::corrupt_data,
                         "relations " + source + ": line " + std::to_string(line) + ": " + what};
}

}  // namespace

core::InitResult<Relations> parse_relations(std::string_view text, const std::string& source) {
  Relations relations;
  RecordLines lines(text);
  std::vector<std::string_view> fields;
  while (lines.next(fields)) {
    if (fields.size() != kColumnNames.size()) {
      return line_error(source, lines.line(),
                        "expected 8 numbers (t1 t2 x y z roll pitch yaw), found " + std::to_string(fields.size()));
    }
    Relation r;
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string problem = parse_seconds(fields[k], k == 0 ? r.t1 : r.t2);
      if (!problem.empty()) return line_error(source, lines.line(), std::string(kColumnNames[k]) + " " + problem);
    }
    std::array<double, 6> v{};
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::string problem = parse_finite(fields[k + 2], v[k]);
      if (!problem.empty()) return line_error(source, lines.line(), std::string(kColumnNames[k + 2]) + " " + problem);
    }
    r.p_1_2_m = Vec3(v[0], v[1], v[2]);
    r.q_1_2 = quat_from_euler_zyx(v[3], v[4], v[5]);
    relations.push_back(r);
  }
  if (relations.empty()) {
    return core::InitError{core::ErrorCode::corrupt_data, "relations " + source + ": no relations in the file"};
  }
  return relations;
}

core::InitResult<Relations> read_relations(const std::string& path) {
  STRATA_TRY(text, read_text_file(path, "relations"));
  return parse_relations(text, path);
}

std::optional<StampedPose> pose_at(const Trajectory& trajectory, core::Timestamp time) {
  if (trajectory.empty() || time < trajectory.front().time || time > trajectory.back().time) return std::nullopt;
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), time,
                                      [](const StampedPose& p, core::Timestamp t) { return p.time < t; });
  if (after->time == time) return *after;
  const StampedPose& before = *(after - 1);
  const double factor =
      static_cast<double>((time - before.time).ns) / static_cast<double>((after->time - before.time).ns);
  StampedPose pose;
  pose.time = time;
  pose.p_world_body_m = before.p_world_body_m + factor * (after->p_world_body_m - before.p_world_body_m);
  pose.q_world_body = before.q_world_body.slerp(factor, after->q_world_body);  // Eigen takes the shorter arc
  return pose;
}

MeanStd mean_and_sample_std(const std::vector<double>& values) {
  MeanStd s;
  if (values.empty()) return s;
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double deviation_sq = 0.0;  // two passes: exact where E[x^2] - E[x]^2 would cancel
  for (const double v : values) deviation_sq += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(deviation_sq / static_cast<double>(values.size() - 1));
  return s;
}

core::InitResult<RelationsMetric> compute_relations_metric(const Trajectory& estimate, const Relations& relations) {
  RelationsMetric metric;
  std::vector<double> e_t, e_t2, e_r, e_r2;
  for (std::size_t i = 0; i < relations.size(); ++i) {
    const Relation& r = relations[i];
    const auto p1 = pose_at(estimate, r.t1);
    const auto p2 = pose_at(estimate, r.t2);
    if (!p1 || !p2) {
      ++metric.skipped;
      continue;
    }
    // (P1^-1 P2) T_1_2^-1, in this order: the translational part is not symmetric in the two ends.
    const Quat q1_inv = p1->q_world_body.conjugate();
    const Quat q_est_1_2 = q1_inv * p2->q_world_body;
    const Vec3 p_est_1_2 = q1_inv * (p2->p_world_body_m - p1->p_world_body_m);
    RelationError e;
    e.relation = i;
    e.q_error = (q_est_1_2 * r.q_1_2.conjugate()).normalized();
    e.p_error_m = p_est_1_2 - e.q_error * r.p_1_2_m;
    e.translation_m = e.p_error_m.norm();
    e.rotation_rad = quat_log(e.q_error).norm();
    const double rotation_deg = e.rotation_rad * kDegPerRad;
    e_t.push_back(e.translation_m);
    e_t2.push_back(e.translation_m * e.translation_m);
    e_r.push_back(rotation_deg);
    e_r2.push_back(rotation_deg * rotation_deg);
    metric.errors.push_back(e);
  }
  metric.used = metric.errors.size();
  if (metric.used == 0) {
    return core::InitError{core::ErrorCode::out_of_range,
                           "relations: none of the " + std::to_string(relations.size()) +
                               " relations lies inside the estimate's time span (" +
                               (estimate.empty() ? std::string("empty")
                                                 : format_seconds(estimate.front().time) + " to " +
                                                       format_seconds(estimate.back().time) + " s") +
                               ")"};
  }
  metric.translation_m = mean_and_sample_std(e_t);
  metric.translation_squared_m2 = mean_and_sample_std(e_t2);
  metric.rotation_deg = mean_and_sample_std(e_r);
  metric.rotation_squared_deg2 = mean_and_sample_std(e_r2);
  return metric;
}

}  // namespace strata::estimator::eval
