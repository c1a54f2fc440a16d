#include "strata/sim/sensor_mount.hpp"

namespace strata::sim {

Eigen::Isometry3d T_world_body(const TrajectoryPoint& point) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = point.q_world_body.normalized().toRotationMatrix();
  T.translation() = point.p_world_body_m;
  return T;
}

Eigen::Isometry3d T_body_sensor(const SensorMount& mount) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = mount.q_body_sensor.normalized().toRotationMatrix();
  T.translation() = mount.p_body_sensor_m;
  return T;
}

Eigen::Isometry3d T_world_sensor(const Trajectory& trajectory, const SensorMount& mount, double t_s) {
  return T_world_body(trajectory.at(t_s + mount.time_offset_s)) * T_body_sensor(mount);
}

ImuTruth imu_truth_at_mount(const Trajectory& trajectory, const SensorMount& mount, double t_s,
                            const Eigen::Vector3d& gravity_world_m_s2) {
  const double t = t_s + mount.time_offset_s;
  const TrajectoryPoint point = trajectory.at(t);
  const ImuTruth body = imu_truth(point, gravity_world_m_s2);
  Eigen::Vector3d f_body = body.accel_body_m_s2;
  const Eigen::Vector3d& r = mount.p_body_sensor_m;
  if (!r.isZero(0.0)) {
    constexpr double kHalfStep_s = 0.5e-3;
    const Eigen::Vector3d alpha =
        (trajectory.at(t + kHalfStep_s).omega_body_rad_s - trajectory.at(t - kHalfStep_s).omega_body_rad_s) /
        (2.0 * kHalfStep_s);
    const Eigen::Vector3d& w = point.omega_body_rad_s;
    f_body += alpha.cross(r) + w.cross(w.cross(r));
  }
  const Eigen::Quaterniond q_sensor_body = mount.q_body_sensor.conjugate();
  return ImuTruth{q_sensor_body * body.gyro_body_rad_s, q_sensor_body * f_body};
}

Eigen::Vector3d v_world_sensor_m_s(const Trajectory& trajectory, const SensorMount& mount, double t_s) {
  const TrajectoryPoint point = trajectory.at(t_s + mount.time_offset_s);
  return point.v_world_m_s + point.q_world_body * point.omega_body_rad_s.cross(mount.p_body_sensor_m);
}

}  // namespace strata::sim
