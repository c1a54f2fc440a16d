#include "strata/estimator/fusion/planar_pose_observation.hpp"

#include <cmath>
#include <numbers>

#include "strata/estimator/filters/error_state.hpp"
#include "strata/estimator/math/so3.hpp"

namespace strata::estimator {

namespace {

double yaw_of(const Quat& q_world_body) { return euler_zyx_from_quat(q_world_body).z(); }

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// payload: x, y, yaw, then the covariance row-major (9).
bool linearize_planar_pose(const NominalState& x, const CustomObservation::Payload& payload, LinearizedMeasurement& out) {
  out.kind = MeasurementKind::absolute_pose;
  out.resize(3);
  out.residual(0) = payload[0] - x.p_world_body_m.x();
  out.residual(1) = payload[1] - x.p_world_body_m.y();
  const double yaw = yaw_of(x.q_world_body);
  out.residual(2) = wrap_pi(payload[2] - yaw);
  out.h_vehicle(0, error_index::kPosition) = 1.0;
  out.h_vehicle(1, error_index::kPosition + 1) = 1.0;
  constexpr double kStep_rad = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    d(k) = kStep_rad;
    const double plus = yaw_of(x.q_world_body * quat_exp(d)), minus = yaw_of(x.q_world_body * quat_exp(-d));
    out.h_vehicle(2, error_index::kAttitude + k) = wrap_pi(plus - minus) / (2.0 * kStep_rad);
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.noise(r, c) = payload[static_cast<std::size_t>(3 + 3 * r + c)];
  }
  out.landmark_slot = -1;
  return std::isfinite(out.residual(2)) && std::abs(x.q_world_body.toRotationMatrix()(2, 0)) < 0.999;
}

}  // namespace

DelayedMeasurement planar_pose_measurement(core::Timestamp t, const PlanarPose& T_world_body, const Mat3& covariance, double gate_chi2) {
  CustomObservation o;
  o.kind = MeasurementKind::absolute_pose;
  o.linearize = &linearize_planar_pose;
  o.payload[0] = T_world_body.x_m;
  o.payload[1] = T_world_body.y_m;
  o.payload[2] = T_world_body.yaw_rad;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) o.payload[static_cast<std::size_t>(3 + 3 * r + c)] = covariance(r, c);
  }
  DelayedMeasurement m;
  m.t = t;
  m.gate_chi2 = gate_chi2;
  m.observation = o;
  return m;
}

}  // namespace strata::estimator
