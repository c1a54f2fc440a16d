// The PMC-SLAM comparison on a short stretch of the simulated roadway (the hover at A and the first
// 35 s of the flight, recorded by the daemon as `strata experiment mine` does): each sensor set
// navigates, the depth camera's heights hold the altitude that the IMU alone loses, the levelled
// scans give roll and pitch within a fraction of a degree, and the same log gives the same numbers.
#include "strata/apps/mine_experiment.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "record_test_support.hpp"

namespace strata::apps {
namespace {

TEST(MineExperiment, DepthHoldsTheHeightAndFullFusionNavigatesTheRoadway) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mine_experiment";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const MineRig rig = mine_rig();
  auto config = parse_config(mine_experiment_config_yaml(rig, dir / "mine.mcap", 1, 40.0), "mine experiment test");
  ASSERT_TRUE(config.ok()) << config.error().message;
  const RunSummary run = testing::run_daemon(config.value());
  ASSERT_TRUE(run.record.closed);
  ASSERT_EQ(run.record.drops, 0u);

  auto first = run_mine_experiment(dir / "mine.mcap", rig, dir);
  ASSERT_TRUE(first.ok()) << first.error().message;
  const MineExperiment& e = first.value();
  ASSERT_EQ(e.runs.size(), 3u);
  EXPECT_EQ(e.undecodable, 0u);
  EXPECT_NEAR(e.flight_s, 40.0, 0.1);
  const MineRunResult& lidar = e.runs[0];
  const MineRunResult& lidar_imu = e.runs[1];
  const MineRunResult& full = e.runs[2];
  for (const MineRunResult& r : e.runs) EXPECT_GT(r.estimates, 300u) << to_string(r.sensors);

  // Full fusion: every scan and nearly every depth frame fused, the flight followed closely.
  EXPECT_GT(full.counters.scans_fused, full.counters.scans * 9 / 10);
  EXPECT_GT(full.counters.heights_fused, full.counters.depth_frames * 8 / 10);
  EXPECT_LT(full.horizontal_rmse_m, 0.5);
  EXPECT_LT(full.vertical_rmse_m, 0.1);
  EXPECT_LT(full.roll_rmse_deg, 0.5);
  EXPECT_LT(full.pitch_rmse_deg, 0.5);
  // Without depth nothing measures the height: it drifts away with the IMU.
  EXPECT_GT(lidar_imu.vertical_rmse_m, 3.0 * full.vertical_rmse_m);
  // Lidar alone cannot see the pitch of the take-off's acceleration, nor keep up along the roadway.
  EXPECT_GT(lidar.pitch_rmse_deg, full.pitch_rmse_deg);
  EXPECT_GT(lidar.horizontal_rmse_m, full.horizontal_rmse_m);

  // The same log, the same numbers.
  auto second = run_mine_experiment(dir / "mine.mcap", rig, {});
  ASSERT_TRUE(second.ok());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(second.value().runs[k].position_rmse_m, e.runs[k].position_rmse_m);
    EXPECT_EQ(second.value().runs[k].attitude_rmse_deg, e.runs[k].attitude_rmse_deg);
  }
}

TEST(MineExperiment, AFileThatIsNoLogIsRefusedByName) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mine_experiment_not_a_log";
  std::filesystem::create_directories(dir);
  const std::filesystem::path not_a_log = dir / "empty.mcap";
  std::ofstream(not_a_log) << "not an mcap file";
  auto result = run_mine_experiment(not_a_log, mine_rig(), {});
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("empty.mcap"), std::string::npos) << result.error().message;
}

}  // namespace
}  // namespace strata::apps
