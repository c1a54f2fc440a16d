#pragma once
// A planar pose of the body (x, y and heading in the world frame), as a 2-D scan matcher measures it
// from a levelled scan: the lidar sees neither height nor tilt, so only these three are fused.
// Residual rows: x, y (metres), then the heading difference wrapped to (-pi, pi]. The heading is the
// Z-Y-X yaw of R_world_body; its Jacobian with respect to the attitude error is found by central
// differences of that yaw under the filter's own error convention (R = R_hat Exp(dtheta)), which
// holds at every attitude short of pitch ±90°. Queued with the absolute poses (same kind).
#include "strata/core/time.hpp"
#include "strata/estimator/fusion/delayed_measurement.hpp"

namespace strata::estimator {

struct PlanarPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

// covariance: of (x, y, yaw), metres and radians; gate_chi2 0 disables the gate.
DelayedMeasurement planar_pose_measurement(core::Timestamp t, const PlanarPose& T_world_body, const Mat3& covariance,
                                           double gate_chi2 = 0.0);

}  // namespace strata::estimator
