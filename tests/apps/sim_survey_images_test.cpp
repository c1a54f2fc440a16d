// Simulated survey flights as image folders (apps/sim_survey_images.hpp): the planned frames follow
// the flight's photos with a nadir camera and the GNSS error model's statistics; written folders read
// back through the survey's own input stage with the truth plus that error, and hold the rendered
// images.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "strata/apps/map_evaluation.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/sim_survey_images.hpp"
#include "strata/estimator/survey/image_folder.hpp"

namespace strata::apps {
namespace {

namespace sv = estimator::survey;

constexpr std::uint64_t kSeed = 3;

std::unique_ptr<SimScenario> field(const char* flight) {
  auto s = SimScenario::create(ScenarioConfig{"field", flight}, kSeed);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return std::move(s).value();
}

std::filesystem::path fresh_dir(const char* name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "strata_sim_survey_images" / name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(SimSurveyFrames, FollowThePlannedPhotosWithANadirCameraAcrossTheTrack) {
  const auto scenario = field("survey-100");
  const std::vector<sim::SurveyPhoto>& photos = scenario->survey_photos();
  ASSERT_EQ(photos.size(), 33u);  // 3 lines of 11 photos 32 m apart (docs/simulation.md)
  SimSurveyImagesOptions options;
  options.seed = kSeed;
  const auto frames = plan_sim_survey_frames(*scenario, sim_survey_camera(*scenario), options);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames.value().size(), photos.size());
  for (std::size_t i = 0; i < photos.size(); ++i) {
    const SimSurveyFrame& f = frames.value()[i];
    SCOPED_TRACE(f.file);
    EXPECT_NEAR(f.t_s, photos[i].t_s, 0.0005);  // rounded to the tags' millisecond
    // The camera at the body's origin, 16 m/s times at most half a millisecond from the planned point.
    EXPECT_LT((f.T_world_camera.translation() - photos[i].p_world_m).norm(), 0.01);
    // Level cruise: optical axis straight down, image x across the east-west lines.
    const Eigen::Matrix3d R = f.T_world_camera.linear();
    EXPECT_GT(-R.col(2).z(), std::cos(0.1 * M_PI / 180.0));
    EXPECT_GT(std::fabs(R.col(0).y()), 0.9999);
    EXPECT_NEAR(f.roll_deg, 0.0, 0.1);
    EXPECT_NEAR(f.pitch_deg, 0.0, 0.1);
    EXPECT_NEAR(std::fabs(f.heading_deg - 180.0), 90.0, 0.1);  // east or west
    if (i > 0) {
      EXPECT_GT(f.t_s, frames.value()[i - 1].t_s);
    }
  }
  EXPECT_EQ(frames.value().front().file, "IMG_0001.jpg");
  EXPECT_EQ(frames.value().back().file, "IMG_0033.jpg");
}

TEST(SimSurveyFrames, GnssErrorHasTheStandardModelsSpreadAndIsSeeded) {
  // Over several seeds' flights (60 photos over ~10 min each, the error correlated over 60 s), the
  // tagged-minus-true error has about the model's 1 m per horizontal axis and 2 m vertical.
  const auto scenario = field("survey-80");
  double sum_h2 = 0.0, sum_v2 = 0.0, max_abs_h = 0.0, max_abs_v = 0.0;
  std::size_t n = 0;
  const estimator::geo::GeodeticPoint origin{kSimWorldOrigin.latitude_deg, kSimWorldOrigin.longitude_deg, kSimWorldOrigin.height_m};
  auto enu = estimator::geo::LocalGeodeticFrame::create(origin);
  ASSERT_TRUE(enu.ok());
  std::vector<double> first_errors;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimSurveyImagesOptions options;
    options.seed = seed;
    const auto frames = plan_sim_survey_frames(*scenario, sim_survey_camera(*scenario), options);
    ASSERT_TRUE(frames.ok());
    first_errors.push_back(frames.value()[5].gnss_error_enu_m.x());
    for (const SimSurveyFrame& f : frames.value()) {
      const auto tagged = enu.value().wgs84_to_enu(f.tagged);
      ASSERT_TRUE(tagged.ok());
      const Eigen::Vector3d e = tagged.value() - f.T_world_camera.translation();
      EXPECT_LT((e - f.gnss_error_enu_m).norm(), 1e-6);  // the tag is the truth plus the error reported
      sum_h2 += e.head<2>().squaredNorm() / 2.0;
      sum_v2 += e.z() * e.z();
      max_abs_h = std::max({max_abs_h, std::fabs(e.x()), std::fabs(e.y())});
      max_abs_v = std::max(max_abs_v, std::fabs(e.z()));
      ++n;
    }
  }
  const double rms_h = std::sqrt(sum_h2 / static_cast<double>(n)), rms_v = std::sqrt(sum_v2 / static_cast<double>(n));
  EXPECT_GT(rms_h, 0.7);
  EXPECT_LT(rms_h, 1.3);
  EXPECT_GT(rms_v, 1.4);
  EXPECT_LT(rms_v, 2.6);
  EXPECT_LT(max_abs_h, 5.0);
  EXPECT_LT(max_abs_v, 10.0);
  // Seeded: another seed, another error; the same seed, the same one.
  EXPECT_NE(first_errors[0], first_errors[1]);
  SimSurveyImagesOptions again;
  again.seed = 1;
  EXPECT_EQ(plan_sim_survey_frames(*scenario, sim_survey_camera(*scenario), again).value()[5].gnss_error_enu_m.x(), first_errors[0]);
}

TEST(SimSurveyFrames, TheSurveysMapFrameAtTheFirstTaggedFixIsWhatTheEvaluationConvertsTo) {
  // strata survey anchors its map at the first frame's tag; strata eval map carries the truth into
  // that frame through WGS84. There the first camera sits at minus its GNSS error, and every other
  // camera at its world position minus that error (the frames are 400 m apart at most: the two ENU
  // frames' tilt moves points by millimetres).
  const auto scenario = field("survey-100");
  SimSurveyImagesOptions options;
  options.seed = kSeed;
  const auto frames = plan_sim_survey_frames(*scenario, sim_survey_camera(*scenario), options);
  ASSERT_TRUE(frames.ok());
  const SimSurveyFrame& first = frames.value().front();
  const mapper::GeodeticAnchor anchor{first.tagged.latitude_deg, first.tagged.longitude_deg, first.tagged.height_m};
  const auto map_frames = MapWorldFrames::create(anchor, kSimWorldOrigin);
  ASSERT_TRUE(map_frames.ok());
  ASSERT_FALSE(map_frames.value().identity());
  // To 0.1 mm: the error is in the world's ENU axes, which differ from the map's by ~1e-5 rad.
  EXPECT_LT((map_frames.value().world_to_map(first.T_world_camera.translation()) + first.gnss_error_enu_m).norm(), 1e-4);
  const Eigen::Vector3d origin_in_map = map_frames.value().world_to_map(Eigen::Vector3d::Zero());
  for (const SimSurveyFrame& f : frames.value()) {
    const Eigen::Vector3d p_map = map_frames.value().world_to_map(f.T_world_camera.translation());
    EXPECT_LT((p_map - origin_in_map - f.T_world_camera.translation()).norm(), 0.02) << f.file;
  }
}

TEST(SimSurveyFrames, NeedASurveyFlight) {
  const auto scenario = field("hover");
  const auto frames = plan_sim_survey_frames(*scenario, sim_survey_camera(*scenario), SimSurveyImagesOptions{});
  ASSERT_FALSE(frames.ok());
  EXPECT_NE(frames.error().message.find("plans no photos"), std::string::npos) << frames.error().message;
}

TEST(SimSurveyImages, ReadBackAsTheTruthPlusTheGnssErrorWithTheRenderedPixels) {
  if (!sim_survey_images_available()) GTEST_SKIP() << "this build has no OpenCV or exiv2";
  const auto scenario = field("survey-100");
  SimSurveyImagesOptions options;
  options.out_dir = fresh_dir("survey-100");
  options.seed = kSeed;
  options.max_frames = 3;
  const auto written = write_sim_survey_images(*scenario, options, stdout);
  ASSERT_TRUE(written.ok()) << written.error().message;
  EXPECT_EQ(written.value().frames, 3u);
  const auto planned = plan_sim_survey_frames(*scenario, sim_survey_camera(*scenario), options);
  ASSERT_TRUE(planned.ok());

  // The survey's folder scan sees the three images and nothing else (the truth is in a subfolder).
  const auto folder = sv::scan_image_folder(options.out_dir);
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  EXPECT_TRUE(folder.value().skipped.empty());
  ASSERT_EQ(folder.value().frames.size(), 3u);
  EXPECT_TRUE(folder.value().utc_time);

  const sim::WorldCameraConfig camera_config = sim_survey_camera(*scenario);
  sim::WorldCamera camera(camera_config, nullptr);
  std::vector<std::byte> rendered(1920u * 1200u * 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const SimSurveyFrame& truth = planned.value()[i];
    SCOPED_TRACE(truth.file);
    const auto frame = sv::read_survey_frame(options.out_dir / truth.file);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    const sv::SurveyFrame& f = frame.value();
    EXPECT_EQ(folder.value().frames[i].name, truth.file);
    // Position: as tagged to 1e-5 arc second and 1 mm, the tag being the truth plus the GNSS error.
    EXPECT_NEAR(f.gps.latitude_deg, truth.tagged.latitude_deg, 1e-8);
    EXPECT_NEAR(f.gps.longitude_deg, truth.tagged.longitude_deg, 1e-8);
    EXPECT_NEAR(f.gps.altitude_m, truth.tagged.height_m, 0.001);
    const double dn_m = (f.gps.latitude_deg - truth.truth.latitude_deg) * 111200.0;
    const double de_m = (f.gps.longitude_deg - truth.truth.longitude_deg) * 111200.0 * std::cos(truth.truth.latitude_deg * M_PI / 180.0);
    EXPECT_NEAR(de_m, truth.gnss_error_enu_m.x(), 0.01);
    EXPECT_NEAR(dn_m, truth.gnss_error_enu_m.y(), 0.01);
    EXPECT_NEAR(f.gps.altitude_m - truth.truth.height_m, truth.gnss_error_enu_m.z(), 0.001);
    EXPECT_LT(std::hypot(de_m, dn_m), 5.0);
    EXPECT_LT(std::fabs(f.gps.altitude_m - truth.truth.height_m), 10.0);
    // The true height: the origin's 488 m plus about 100 m above the field's centre.
    EXPECT_NEAR(truth.truth.height_m, kSimWorldOrigin.height_m + truth.T_world_camera.translation().z(), 0.01);
    // Time: UTC at the photo's millisecond.
    EXPECT_TRUE(f.utc_time);
    EXPECT_EQ(f.capture_time.ns, (kSimUtcAtZero_s * 1000 + std::llround(truth.t_s * 1000.0)) * 1'000'000);
    // Camera: the renderer's size and focal length in pixels.
    EXPECT_EQ(f.camera.width_px, 1920);
    EXPECT_EQ(f.camera.height_px, 1200);
    EXPECT_NEAR(f.camera.focal_px, 1500.0, 1e-3);
    EXPECT_NEAR(f.camera.focal_length_mm, 8.79, 1e-6);
    EXPECT_EQ(f.attitude.source, sv::AttitudeSource::sensefly_xmp);
    EXPECT_NEAR(f.attitude.yaw_deg, truth.heading_deg, 1e-4);

    // Pixels: the rendered frame, through JPEG at quality 90.
    const auto image = sv::load_survey_image(f, 1920);
    ASSERT_TRUE(image.ok()) << image.error().message;
    const sv::Image8& rgb = image.value().rgb;
    ASSERT_EQ(rgb.width, 1920);
    ASSERT_EQ(rgb.height, 1200);
    ASSERT_EQ(rgb.channels, 3);
    camera.render(rendered, core::Timestamp::from_seconds(truth.t_s), i);
    double sum_abs = 0.0, sum = 0.0, sum2 = 0.0;
    for (std::size_t p = 0; p < rgb.pixels.size(); ++p) {
      const double v = rgb.pixels[p];
      sum_abs += std::fabs(v - static_cast<double>(std::to_integer<int>(rendered[p])));
      sum += v;
      sum2 += v * v;
    }
    const auto count = static_cast<double>(rgb.pixels.size());
    EXPECT_LT(sum_abs / count, 3.0);  // mean |JPEG - rendered| in grey levels
    const double mean = sum / count;
    EXPECT_GT(std::sqrt(sum2 / count - mean * mean), 10.0);  // not blank: the field's texture
  }

  // The truth file: the comment lines, the header and one row per frame.
  std::ifstream csv(written.value().truth_path);
  ASSERT_TRUE(csv.good());
  std::string line;
  std::size_t comments = 0, rows = 0;
  while (std::getline(csv, line)) {
    if (line.rfind('#', 0) == 0) {
      ++comments;
    } else if (line.rfind("file,", 0) == 0) {
      EXPECT_EQ(rows, 0u);
    } else {
      ++rows;
    }
  }
  EXPECT_EQ(comments, 4u);
  EXPECT_EQ(rows, 3u);
}

}  // namespace
}  // namespace strata::apps
