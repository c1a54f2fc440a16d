// The real Seneca survey (../shared/data/seneca, 167 JPEGs of a senseFly Swinglet CAM): every frame
// read, in capture order, with the values of the folder's image_index.csv to the digits it gives.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <exiv2/exiv2.hpp>

#include "strata/estimator/survey/capture_time.hpp"
#include "strata/estimator/survey/image_folder.hpp"

namespace strata::estimator::survey {
namespace {

namespace fs = std::filesystem;

const fs::path kSeneca = STRATA_SENECA;

struct IndexRow {
  std::string filename, width, height, lat, lon, alt, roll, pitch, heading, utc, local;
};

std::vector<IndexRow> read_index() {
  std::ifstream in(kSeneca / "image_index.csv");
  std::vector<IndexRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    if (c.size() != 13) ADD_FAILURE() << "bad index line: " << line;
    else rows.push_back({c[0], c[1], c[2], c[3], c[4], c[5], c[8], c[9], c[10], c[11], c[12]});
  }
  return rows;
}

std::string fixed(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

TEST(SenecaInput, EveryFrameMatchesTheIndexInUtcOrder) {
  const auto rows = read_index();
  ASSERT_EQ(rows.size(), 167U);
  const auto folder = scan_image_folder(kSeneca / "images");
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  const ImageFolder& f = folder.value();
  for (const auto& s : f.skipped) ADD_FAILURE() << s.message;
  ASSERT_EQ(f.frames.size(), rows.size());
  EXPECT_TRUE(f.utc_time);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SurveyFrame& frame = f.frames[i];
    const IndexRow& row = rows[i];
    SCOPED_TRACE(row.filename);
    EXPECT_EQ(frame.name, row.filename);
    EXPECT_EQ(std::to_string(frame.camera.width_px), row.width);
    EXPECT_EQ(std::to_string(frame.camera.height_px), row.height);
    EXPECT_EQ(fixed(frame.gps.latitude_deg, 7), row.lat);
    EXPECT_EQ(fixed(frame.gps.longitude_deg, 7), row.lon);
    EXPECT_EQ(fixed(frame.gps.altitude_m, 3), row.alt);
    EXPECT_EQ(frame.attitude.source, AttitudeSource::sensefly_xmp);
    EXPECT_EQ(fixed(frame.attitude.roll_deg, 3), row.roll);
    EXPECT_EQ(fixed(frame.attitude.pitch_deg, 3), row.pitch);
    EXPECT_EQ(fixed(frame.attitude.yaw_deg, 3), row.heading);
    EXPECT_TRUE(frame.utc_time);
    EXPECT_EQ(format_exif_datetime(frame.capture_time), row.utc);
    // The sensor is 6.198 mm wide in every file (README): 4.3 mm is 1249 px at 1800 px, 1124 at 1620.
    EXPECT_NEAR(frame.camera.sensor_width_mm, 6.198, 0.0005);
    EXPECT_DOUBLE_EQ(frame.camera.focal_length_mm, 4.3);
    EXPECT_NEAR(frame.camera.focal_px, 4.3 / frame.camera.sensor_width_mm * frame.camera.width_px, 1e-9);
  }
  EXPECT_NEAR(f.frames[1].camera.focal_px, 1248.9, 0.05);
  EXPECT_NEAR(f.frames[0].camera.focal_px, 1124.0, 0.05);
  // 17:38:03 to 17:57:16 UTC.
  EXPECT_EQ((f.frames.back().capture_time - f.frames.front().capture_time).ns, 1153LL * 1000000000);
}

// Copies of the first six frames named against their time order, one without its XMP UTCTime: the
// folder falls back to the camera clock for all, which is the index's local DateTimeOriginal.
TEST(SenecaInput, CameraClockOrderWhenOneFrameLacksUtc) {
  const auto rows = read_index();
  const fs::path dir = fs::path(::testing::TempDir()) / "strata_survey_seneca_clock";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::size_t n = 6;
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path copy = dir / ("frame_" + std::to_string(n - i) + ".jpg");
    fs::copy_file(kSeneca / "images" / rows[i].filename, copy);
    fs::permissions(copy, fs::perms::owner_write, fs::perm_options::add);
  }
  {
    auto image = Exiv2::ImageFactory::open((dir / "frame_3.jpg").string());
    image->readMetadata();
    Exiv2::XmpData xmp = image->xmpData();
    xmp.erase(xmp.findKey(Exiv2::XmpKey("Xmp.sensefly.UTCTime")));
    image->setXmpData(xmp);
    image->writeMetadata();
  }
  const auto folder = scan_image_folder(dir);
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  EXPECT_FALSE(folder.value().utc_time);
  ASSERT_EQ(folder.value().frames.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(folder.value().frames[i].name, "frame_" + std::to_string(n - i) + ".jpg");
    EXPECT_EQ(format_exif_datetime(folder.value().frames[i].capture_time), rows[i].local);
    EXPECT_FALSE(folder.value().frames[i].utc_time);
  }
}

TEST(SenecaInput, HalfSizePixels) {
  const auto frame = read_survey_frame(kSeneca / "images" / "IMG_0447.jpg");
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  const auto image = load_survey_image(frame.value(), 900);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image.value().downscale, 2);
  EXPECT_EQ(image.value().grey.width, 900);
  EXPECT_EQ(image.value().grey.height, 675);
  EXPECT_EQ(image.value().rgb.pixels.size(), 900U * 675U * 3U);
  EXPECT_NEAR(image.value().camera.focal_px, frame.value().camera.focal_px / 2.0, 1e-12);
}

}  // namespace
}  // namespace strata::estimator::survey
