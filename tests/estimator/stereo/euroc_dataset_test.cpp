// The EuRoC folder reader on small folders written here: the keys it needs, and bad input reported,
// counted and skipped.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "strata/estimator/stereo/euroc_dataset.hpp"

namespace strata::estimator::stereo {
namespace {

namespace fs = std::filesystem;

const char* kImuYaml =
    "%YAML:1.0\nsensor_type: imu\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0,\n         0.0, 1.0, 0.0, 0.0,\n"
    "         0.0, 0.0, 1.0, 0.0,\n         0.0, 0.0, 0.0, 1.0]\nrate_hz: 200\n"
    "gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]\ngyroscope_random_walk: 1.9393e-05\n"
    "accelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";

std::string camera_yaml(double tx) {
  return "%YAML:1.0\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, " + std::to_string(tx) +
         ",\n         0.0, 1.0, 0.0, 0.0,\n         0.0, 0.0, 1.0, 0.0,\n         0.0, 0.0, 0.0, 1.0]\n"
         "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
         "distortion_model: radial-tangential\ndistortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

struct Folder {
  fs::path root;
  explicit Folder(const std::string& name) : root(fs::path(::testing::TempDir()) / name) {
    fs::remove_all(root);
    const fs::path m = root / "mav0";
    write(m / "imu0" / "sensor.yaml", kImuYaml);
    write(m / "cam0" / "sensor.yaml", camera_yaml(0.0));
    write(m / "cam1" / "sensor.yaml", camera_yaml(0.11));
    write(m / "imu0" / "data.csv",
          "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n"
          "1000000000,0.001,0.002,0.003,9.8,0.0,0.1\n"
          "1005000000,0.001,0.002,abc,9.8,0.0,0.1\n"      // not a number
          "1010000000,0.001,0.002,0.003,9.8,0.0\n"        // six columns
          "1000000000,0.001,0.002,0.003,9.8,0.0,0.1\n"    // not after the previous
          "1015000000,0.001,0.002,0.003,9.8,0.0,0.1\r\n");  // CRLF is fine
    for (const char* cam : {"cam0", "cam1"}) {
      for (const char* stamp : {"1000000000", "1050000000", "1100000000"}) write(m / cam / "data" / (std::string(stamp) + ".png"), "x");
    }
    write(m / "cam0" / "data.csv", "#timestamp [ns],filename\n1000000000,1000000000.png\n1050000000,1050000000.png\n1100000000,1100000000.png\n");
    write(m / "cam1" / "data.csv",
          "#timestamp [ns],filename\n1000000000,1000000000.png\n1050000000\n1100000000,1100000000.png\n1150000000,1150000000.png\n");
  }
};

bool any_warning(const EurocDataset& d, const std::string& part) {
  for (const auto& w : d.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(EurocDataset, ReadsTheKeysAndSkipsWhatIsBroken) {
  const Folder f("euroc_reader");
  const auto read = read_euroc(f.root.string());
  ASSERT_TRUE(read.ok()) << read.error().message;
  const EurocDataset& d = read.value();
  EXPECT_EQ(d.imu.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(d.imu.rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(d.imu.noise.gyro_noise_density_rad_s_sqrt_hz, 1.6968e-04);
  EXPECT_DOUBLE_EQ(d.rig.cam0.fx_px, 458.654);
  EXPECT_DOUBLE_EQ(d.rig.cam0.k1, -0.28340811);
  EXPECT_EQ(d.rig.cam0.width_px, 752);
  EXPECT_DOUBLE_EQ(d.rig.T_body_cam1.t_m.x(), 0.11);
  // IMU: three broken lines; cam1: one without a filename, one whose PNG is missing. The pair at
  // 1.05 s lost its right image, so two pairs remain.
  EXPECT_EQ(d.bad_csv_lines, 4u);
  EXPECT_EQ(d.rows_without_png, 1u);
  EXPECT_EQ(d.rows_without_partner, 1u);
  ASSERT_EQ(d.frames.size(), 2u);
  EXPECT_EQ(d.frames[1].t.ns, 1'100'000'000);
  EXPECT_TRUE(any_warning(d, "imu0/data.csv: line 3: not a timestamp in ns and six finite numbers"));
  EXPECT_TRUE(any_warning(d, "imu0/data.csv: line 4: expected 7 columns"));
  EXPECT_TRUE(any_warning(d, "imu0/data.csv: line 5: timestamp not after"));
  EXPECT_TRUE(any_warning(d, "cam1/data.csv: line 3: expected 'timestamp [ns],filename'"));
  EXPECT_TRUE(any_warning(d, "1150000000.png is missing"));
}

TEST(EurocDataset, YamlErrorsNameTheFileAndTheKey) {
  const Folder f("euroc_yaml");
  const fs::path cam0 = f.root / "mav0" / "cam0" / "sensor.yaml";
  std::string yaml = camera_yaml(0.0);
  write(cam0, yaml.substr(0, yaml.find("intrinsics")) + yaml.substr(yaml.find("distortion_model")));
  auto read = read_euroc(f.root.string());
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("cam0/sensor.yaml: intrinsics: missing"), std::string::npos) << read.error().message;

  write(cam0, yaml.replace(yaml.find("458.654"), 7, "4x8.654"));
  read = read_euroc(f.root.string());
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("intrinsics: '4x8.654' is not a finite number (line 12)"), std::string::npos)
      << read.error().message;

  EXPECT_FALSE(euroc_yaml_numbers("T_BS:\n  data: [1, 2,\n", "T_BS", "x.yaml").ok());
  EXPECT_FALSE(euroc_yaml_numbers("T_BS:\n  cols: 4\nrate_hz: 3\n", "T_BS", "x.yaml").ok());
  const auto flow = euroc_yaml_numbers("resolution: [752, 480] # w h\n", "resolution", "x.yaml");
  ASSERT_TRUE(flow.ok());
  EXPECT_EQ(flow.value(), (std::vector<double>{752.0, 480.0}));
}

TEST(EurocDataset, AMissingFolderIsAnError) {
  const auto read = read_euroc((fs::path(::testing::TempDir()) / "no_such_euroc").string());
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("no mav0/ with imu0/, cam0/ and cam1/"), std::string::npos);
}

}  // namespace
}  // namespace strata::estimator::stereo
