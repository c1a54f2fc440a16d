#pragma once
// The PMC-SLAM experiment (002_… §5) on the simulated mine roadway: one flight from A to B with the
// IMU, the RPLIDAR and the D435i, recorded by the daemon, then navigated from the log's decoded
// samples three times, with lidar, lidar + IMU and lidar + IMU + depth (LidarInertialNavigator),
// and each trajectory's position and attitude errors against the recorded truth (docs/estimator.md,
// "Mine roadway"). The log is read twice (the truth first, for the start pose, then the sensors in
// log order); the three navigators see the same messages.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/apps/navigation/lidar_inertial_navigator.hpp"
#include "strata/core/status.hpp"
#include "strata/sim/sensor_mount.hpp"

namespace strata::apps {

// The vehicle the experiment flies: the BMI055 at the body origin, the RPLIDAR 12 cm above it, the
// D435i 15 cm ahead looking forward, depth at 424 x 240 and 6 fps (enough for the floor's height,
// and a log of about 1.5 MB/s). Both the simulation's configuration and the navigators take the
// mounts from here.
struct MineRig {
  sim::SensorMount imu, lidar, depth;
  int depth_width = 424, depth_height = 240, depth_fps = 6;
};
MineRig mine_rig();
// The daemon configuration that flies the rig along the roadway and records it to log_path
// (duration_s 0: the whole flight).
std::string mine_experiment_config_yaml(const MineRig& rig, const std::filesystem::path& log_path, std::uint64_t seed,
                                        double duration_s);

struct MineRunResult {
  MineSensorSet sensors = MineSensorSet::lidar;
  std::size_t estimates = 0;
  double position_rmse_m = 0.0, horizontal_rmse_m = 0.0, vertical_rmse_m = 0.0;
  double final_error_m = 0.0;  // at the last estimate
  double attitude_rmse_deg = 0.0;  // the angle of R_true^T R_est
  double roll_rmse_deg = 0.0, pitch_rmse_deg = 0.0, yaw_rmse_deg = 0.0;
  NavigatorCounters counters;
};

struct MineExperiment {
  double flight_s = 0.0;    // truth span
  double path_m = 0.0;      // length of the true path
  std::size_t truth_poses = 0;
  std::size_t undecodable = 0;  // messages of the channels used that did not decode
  std::vector<MineRunResult> runs;
  std::vector<std::string> damage;  // what the log reader reported
};

// Navigates the log (channels /imu0/imu, /lidar0/scan, /depth0/image + camera_info, /truth/pose)
// with each sensor set; trajectories_dir non-empty: each run's estimates also as <set>.tum there.
core::InitResult<MineExperiment> run_mine_experiment(const std::filesystem::path& log, const MineRig& rig,
                                                     const std::filesystem::path& trajectories_dir);

}  // namespace strata::apps
