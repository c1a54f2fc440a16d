#pragma once
// Where a simulated sensor sits on the vehicle and which world it looks at: the one description every
// scene-mode emulator shares (BMI055, RPLIDAR, D435i, GNSS antenna, gimbal camera).
// Frames: world ENU, body FLU (trajectory.hpp); the sensor frame is whatever the emulator documents
// (e.g. the depth camera's optical frame). q_body_sensor maps sensor vectors into the body and
// p_body_sensor_m is the sensor's origin in the body. A sample the sensor stamps at time t sees the
// vehicle at trajectory time t + time_offset_s (its clock runs that much behind the truth).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "strata/sim/trajectory.hpp"
#include "strata/sim/world/world.hpp"

namespace strata::sim {

struct SensorMount {
  Eigen::Quaterniond q_body_sensor = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_body_sensor_m = Eigen::Vector3d::Zero();
  double time_offset_s = 0.0;
};

// What a scene-mode emulator samples; both must outlive it.
struct SceneRef {
  const world::World* world = nullptr;
  const Trajectory* trajectory = nullptr;
};

Eigen::Isometry3d T_world_body(const TrajectoryPoint& point);
Eigen::Isometry3d T_body_sensor(const SensorMount& mount);
// The sensor's pose at its own time t_s (the trajectory is evaluated at t_s + time_offset_s).
Eigen::Isometry3d T_world_sensor(const Trajectory& trajectory, const SensorMount& mount, double t_s);

// What a perfect IMU at the mount measures at its time t_s, in its own axes: the body rate and the
// specific force at the lever arm (body specific force + α × r + ω × (ω × r)). α comes from a central
// difference of the body rate over 1 ms, because trajectories give rates, not angular accelerations.
ImuTruth imu_truth_at_mount(const Trajectory& trajectory, const SensorMount& mount, double t_s,
                            const Eigen::Vector3d& gravity_world_m_s2);

// The sensor origin's velocity in the world at t_s (body velocity + R ω × r).
Eigen::Vector3d v_world_sensor_m_s(const Trajectory& trajectory, const SensorMount& mount, double t_s);

}  // namespace strata::sim
