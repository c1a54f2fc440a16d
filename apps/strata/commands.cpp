#include "commands.hpp"

namespace strata::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"version", "print the version and the build's configuration", cmd_version},
      {"config", "check a stratad configuration file (config check FILE)", cmd_config},
      {"devsim", "serve an emulated device on a pseudo-terminal (devsim rplidar|gnss --pty PATH)", cmd_devsim},
      {"probe", "talk to a real device and print what it sends (probe rplidar|gnss --port PATH)", cmd_probe},
      {"eval", "trajectory error of a TUM estimate against a reference (eval ate|rpe --est FILE --ref FILE), or a map's DSM and orthophoto error against its simulated world (eval map MAPDIR --world NAME)", cmd_eval},
      {"experiment", "the PMC-SLAM comparison on the simulated mine roadway: lidar, lidar + IMU, lidar + IMU + depth (experiment mine)", cmd_experiment},
      {"export", "write a map directory's layers: occupancy, DSM, orthomosaic, web tiles, point cloud, mesh (export MAPDIR --to DIR)", cmd_export},
      {"fuse", "merge two saved landmark maps into the first one's frame (fuse MAP_A MAP_B --out FILE)", cmd_fuse},
      {"run", "run the daemon's job in this process with a progress bar (run CONFIG)", cmd_run},
      {"record", "run the daemon's job and record every device into an MCAP log (record CONFIG --out LOG)", cmd_record},
      {"sim", "fly a simulated flight through a seeded world and record it (sim WORLD --flight NAME --out LOG)", cmd_sim},
      {"tum", "write a pose channel of a log as a TUM trajectory (tum LOG --topic /navigation/pose)", cmd_tum},
      {"replay", "run the recorded devices' drivers again from a log's device channels (replay LOG)", cmd_replay},
      {"slam2d", "planar lidar SLAM on a Freiburg-format scan and odometry log, writing a TUM trajectory (slam2d --scans FILE --odom FILE --out TRAJ.tum)", cmd_slam2d},
      {"survey", "geotagged aerial frames to poses, DSM, orthomosaic, mesh and report (survey --images DIR --out DIR)", cmd_survey},
      {"vio", "the stereo + IMU front end on a EuRoC folder, written as a TUM trajectory (vio --euroc DIR --out TRAJ.tum)", cmd_vio},
      {"info", "channels, rates, gaps and damage of an MCAP log (info LOG [--json])", cmd_info},
  };
  return list;
}

}  // namespace strata::cli
