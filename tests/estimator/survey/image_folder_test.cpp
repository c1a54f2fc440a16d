// The survey input stage on JPEGs written here: the tags it reads and their conventions, the capture
// order, and every kind of bad file reported with its name, counted and skipped.
#include <gtest/gtest.h>

#include <cmath>

#include "strata/estimator/survey/capture_time.hpp"
#include "strata/estimator/survey/image_folder.hpp"
#include "tagged_jpeg.hpp"

namespace strata::estimator::survey {
namespace {

namespace fs = std::filesystem;
using testing::camera_tags;
using testing::write_tagged_jpeg;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("strata_survey_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::uint8_t> read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SurveyFrame, ExifTagsAndTheirConventions) {
  const fs::path dir = fresh_dir("exif");
  write_tagged_jpeg(dir / "a.jpg", 64, 48, [](Exiv2::ExifData& exif, Exiv2::XmpData&) {
    camera_tags(exif, "2013:06:04 13:37:29");
    exif["Exif.GPSInfo.GPSAltitudeRef"] = uint8_t(1);           // below sea level
    exif["Exif.Photo.PixelXDimension"] = uint32_t(4000);        // stale, as after a resize
    exif["Exif.Photo.PixelYDimension"] = uint32_t(3000);
  });
  const auto f = read_survey_frame(dir / "a.jpg");
  ASSERT_TRUE(f.ok()) << f.error().message;
  const SurveyFrame& frame = f.value();
  EXPECT_EQ(frame.name, "a.jpg");
  EXPECT_TRUE(frame.gps.valid);
  EXPECT_NEAR(frame.gps.latitude_deg, -(41.0 + 2.0 / 60.0 + 30093.0 / 6250.0 / 3600.0), 1e-12);
  EXPECT_NEAR(frame.gps.longitude_deg, -(83.0 + 18.0 / 60.0 + 36832.0 / 1787.0 / 3600.0), 1e-12);
  EXPECT_NEAR(frame.gps.altitude_m, -404228.0 / 1435.0, 1e-9);
  // The size is the JPEG frame header's, not PixelXDimension's.
  EXPECT_EQ(frame.camera.width_px, 64);
  EXPECT_EQ(frame.camera.height_px, 48);
  EXPECT_DOUBLE_EQ(frame.camera.focal_length_mm, 4.3);
  EXPECT_NEAR(frame.camera.sensor_width_mm, 64.0 / (450000.0 / 61.0) * 25.4, 1e-12);
  EXPECT_NEAR(frame.camera.focal_px, 4.3 * (450000.0 / 61.0) / 25.4, 1e-9);
  // No UTC tag: the camera clock, as if it were UTC.
  EXPECT_FALSE(frame.utc_time);
  EXPECT_EQ(format_exif_datetime(frame.capture_time), "2013:06:04 13:37:29");
  EXPECT_EQ(frame.attitude.source, AttitudeSource::none);
}

TEST(SurveyFrame, GpsTimeStampsAreUtcAndFocalPlaneUnitsAreHonoured) {
  const fs::path dir = fresh_dir("gps_time");
  write_tagged_jpeg(dir / "b.jpg", 40, 30, [](Exiv2::ExifData& exif, Exiv2::XmpData&) {
    camera_tags(exif, "2013:06:04 13:37:29");
    exif["Exif.GPSInfo.GPSDateStamp"] = "2013:06:04";
    exif["Exif.GPSInfo.GPSTimeStamp"] = "17/1 38/1 3500/1000";
    exif["Exif.Photo.FocalPlaneXResolution"] = "250/1";
    exif["Exif.Photo.FocalPlaneResolutionUnit"] = uint16_t(4);  // mm
  });
  const auto f = read_survey_frame(dir / "b.jpg");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_TRUE(f.value().utc_time);
  EXPECT_EQ(f.value().capture_time, *parse_xmp_datetime("2013-06-04T17:38:03.5Z"));
  EXPECT_DOUBLE_EQ(f.value().camera.sensor_width_mm, 40.0 / 250.0);
  EXPECT_DOUBLE_EQ(f.value().camera.focal_px, 4.3 * 250.0);
}

TEST(SurveyFrame, SenseflyXmp) {
  const fs::path dir = fresh_dir("sensefly");
  write_tagged_jpeg(dir / "s.jpg", 32, 24, [](Exiv2::ExifData& exif, Exiv2::XmpData& xmp) {
    camera_tags(exif, "2013:06:04 13:37:29");
    xmp["Xmp.sensefly.RollAngle"] = "-2.933370113000000";
    xmp["Xmp.sensefly.PitchAngle"] = "2.563315153000000";
    xmp["Xmp.sensefly.Heading"] = "70.062057499999995";
    xmp["Xmp.sensefly.UTCTime"] = "2013-06-04T17:38:03";
  });
  const auto f = read_survey_frame(dir / "s.jpg");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f.value().attitude.source, AttitudeSource::sensefly_xmp);
  EXPECT_DOUBLE_EQ(f.value().attitude.roll_deg, -2.933370113);
  EXPECT_DOUBLE_EQ(f.value().attitude.pitch_deg, 2.563315153);
  EXPECT_DOUBLE_EQ(f.value().attitude.yaw_deg, 70.0620575);
  EXPECT_TRUE(f.value().utc_time);
  EXPECT_EQ(format_exif_datetime(f.value().capture_time), "2013:06:04 17:38:03");
}

TEST(SurveyFrame, DjiGimbalAttitudeAndXmpPositionWithoutExifGps) {
  const fs::path dir = fresh_dir("dji");
  write_tagged_jpeg(dir / "DJI_0001.JPG", 32, 24, [](Exiv2::ExifData& exif, Exiv2::XmpData& xmp) {
    exif["Exif.Photo.DateTimeOriginal"] = "2021:05:01 10:00:00";
    exif["Exif.Photo.SubSecTimeOriginal"] = "25";
    xmp["Xmp.drone-dji.GpsLatitude"] = "+47.3977419";
    xmp["Xmp.drone-dji.GpsLongtitude"] = "+8.5455938";  // the spelling of some DJI firmware
    xmp["Xmp.drone-dji.AbsoluteAltitude"] = "+488.03";
    xmp["Xmp.drone-dji.GimbalRollDegree"] = "+0.00";
    xmp["Xmp.drone-dji.GimbalPitchDegree"] = "-90.00";
    xmp["Xmp.drone-dji.GimbalYawDegree"] = "+12.50";
    xmp["Xmp.drone-dji.FlightRollDegree"] = "+1.20";
    xmp["Xmp.drone-dji.FlightPitchDegree"] = "-3.40";
    xmp["Xmp.drone-dji.FlightYawDegree"] = "+13.10";
  });
  const auto f = read_survey_frame(dir / "DJI_0001.JPG");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_DOUBLE_EQ(f.value().gps.latitude_deg, 47.3977419);
  EXPECT_DOUBLE_EQ(f.value().gps.longitude_deg, 8.5455938);
  EXPECT_DOUBLE_EQ(f.value().gps.altitude_m, 488.03);
  // The gimbal's attitude is the camera's: it wins over the airframe's.
  EXPECT_EQ(f.value().attitude.source, AttitudeSource::dji_gimbal_xmp);
  EXPECT_DOUBLE_EQ(f.value().attitude.pitch_deg, -90.0);
  EXPECT_DOUBLE_EQ(f.value().attitude.yaw_deg, 12.5);
  EXPECT_EQ(f.value().capture_time, *parse_exif_datetime("2021:05:01 10:00:00") + core::Duration::milliseconds(250));
  // No focal length: no nominal intrinsics, and that is not an error.
  EXPECT_EQ(f.value().camera.focal_px, 0.0);
}

TEST(SurveyFrame, DjiFlightAttitudeAloneIsTheAirframes) {
  const fs::path dir = fresh_dir("dji_flight");
  write_tagged_jpeg(dir / "f.jpg", 32, 24, [](Exiv2::ExifData& exif, Exiv2::XmpData& xmp) {
    camera_tags(exif, "2021:05:01 10:00:00");
    xmp["Xmp.drone-dji.FlightRollDegree"] = "+1.20";
    xmp["Xmp.drone-dji.FlightPitchDegree"] = "-3.40";
    xmp["Xmp.drone-dji.FlightYawDegree"] = "-170.5";
  });
  const auto f = read_survey_frame(dir / "f.jpg");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f.value().attitude.source, AttitudeSource::dji_flight_xmp);
  EXPECT_DOUBLE_EQ(f.value().attitude.roll_deg, 1.2);
  EXPECT_DOUBLE_EQ(f.value().attitude.yaw_deg, -170.5);
}

TEST(SurveyFrame, MalformedTagsAreNamed) {
  const fs::path dir = fresh_dir("malformed");
  write_tagged_jpeg(dir / "m.jpg", 32, 24, [](Exiv2::ExifData& exif, Exiv2::XmpData& xmp) {
    camera_tags(exif, "2021:05:01 10:00:00");
    xmp["Xmp.drone-dji.GimbalRollDegree"] = "level";
    xmp["Xmp.drone-dji.GimbalPitchDegree"] = "-90.00";
    xmp["Xmp.drone-dji.GimbalYawDegree"] = "+12.50";
  });
  const auto f = read_survey_frame(dir / "m.jpg");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().problem, FrameProblem::bad_metadata);
  EXPECT_EQ(f.error().message, (dir / "m.jpg").string() + ": XMP GimbalRollDegree 'level' is not a number");

  write_tagged_jpeg(dir / "ref.jpg", 32, 24, [](Exiv2::ExifData& exif, Exiv2::XmpData&) {
    camera_tags(exif, "2021:05:01 10:00:00");
    exif["Exif.GPSInfo.GPSLongitudeRef"] = "X";
  });
  const auto r = read_survey_frame(dir / "ref.jpg");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().problem, FrameProblem::no_gps);
  EXPECT_NE(r.error().message.find("GPSLatitudeRef/GPSLongitudeRef 'S'/'X'"), std::string::npos) << r.error().message;

  write_tagged_jpeg(dir / "null_island.jpg", 32, 24, [](Exiv2::ExifData& exif, Exiv2::XmpData&) {
    camera_tags(exif, "2021:05:01 10:00:00");
    exif["Exif.GPSInfo.GPSLatitude"] = "0/1 0/1 0/1";
    exif["Exif.GPSInfo.GPSLongitude"] = "0/1 0/1 0/1";
  });
  EXPECT_EQ(read_survey_frame(dir / "null_island.jpg").error().problem, FrameProblem::no_gps);
}

TEST(SurveyFrame, CorruptExifSegmentIsAnErrorNotAnException) {
  const fs::path dir = fresh_dir("corrupt_exif");
  std::vector<std::uint8_t> bytes = testing::encode_jpeg(cv::Mat(16, 16, CV_8UC3, cv::Scalar(10, 20, 30)));
  // An APP1 Exif segment whose TIFF header claims its first directory lies far outside the segment.
  const std::vector<std::uint8_t> app1 = {0xFF, 0xE1, 0x00, 0x16, 'E', 'x', 'i', 'f', 0, 0, 'I', 'I', 42, 0,
                                          0xFF, 0xFF, 0xFF, 0x7F, 0x05, 0x00, 0x01, 0x88, 0x02, 0x00};
  bytes.insert(bytes.begin() + 2, app1.begin(), app1.end());
  testing::write_bytes(dir / "c.jpg", bytes);
  const auto f = read_survey_frame(dir / "c.jpg");
  ASSERT_FALSE(f.ok());
  EXPECT_TRUE(f.error().problem == FrameProblem::bad_metadata || f.error().problem == FrameProblem::no_gps) << f.error().message;
  EXPECT_EQ(f.error().message.rfind((dir / "c.jpg").string() + ": ", 0), 0U) << f.error().message;
}

TEST(ImageFolder, CaptureOrderAndEveryBadFileSkippedWithItsReason) {
  const fs::path dir = fresh_dir("folder");
  // Names against time order; c and d share a second (ordered by name), e is a copy of b.
  write_tagged_jpeg(dir / "a.jpg", 32, 24, [](auto& exif, auto&) { camera_tags(exif, "2013:06:04 13:40:00"); });
  write_tagged_jpeg(dir / "b.jpg", 32, 24, [](auto& exif, auto&) { camera_tags(exif, "2013:06:04 13:37:29"); });
  write_tagged_jpeg(dir / "d.jpg", 32, 24, [](auto& exif, auto&) {
    camera_tags(exif, "2013:06:04 13:38:00");
    exif["Exif.GPSInfo.GPSAltitude"] = "300/1";
  });
  write_tagged_jpeg(dir / "c.jpg", 32, 24, [](auto& exif, auto&) { camera_tags(exif, "2013:06:04 13:38:00"); });
  fs::copy_file(dir / "b.jpg", dir / "e.jpg");
  write_tagged_jpeg(dir / "no_gps.jpg", 32, 24, [](auto& exif, auto&) { exif["Exif.Photo.DateTimeOriginal"] = "2013:06:04 13:39:00"; });
  write_tagged_jpeg(dir / "no_time.jpg", 32, 24, [](auto& exif, auto&) {
    camera_tags(exif, "0000:00:00 00:00:00");
  });
  testing::write_bytes(dir / "notes.txt", {'h', 'i', '\n'});
  testing::write_bytes(dir / ".DS_Store", {0, 0, 0, 1});  // hidden: not even reported
  std::vector<std::uint8_t> cut = read_all(dir / "a.jpg");
  cut.resize(cut.size() - 100);
  testing::write_bytes(dir / "truncated.jpg", cut);
  fs::create_directories(dir / "subfolder");

  const auto folder = scan_image_folder(dir);
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  const ImageFolder& f = folder.value();
  EXPECT_FALSE(f.utc_time);
  std::vector<std::string> names;
  for (const auto& frame : f.frames) names.push_back(frame.name);
  EXPECT_EQ(names, (std::vector<std::string>{"b.jpg", "c.jpg", "d.jpg", "a.jpg"}));

  ASSERT_EQ(f.skipped.size(), 5U);
  const auto expect_skip = [&](std::size_t i, const char* name, FrameProblem problem, const std::string& says) {
    EXPECT_EQ(f.skipped[i].path.filename(), name);
    EXPECT_EQ(f.skipped[i].problem, problem) << f.skipped[i].message;
    EXPECT_EQ(f.skipped[i].message.rfind((dir / name).string() + ": ", 0), 0U) << f.skipped[i].message;
    EXPECT_NE(f.skipped[i].message.find(says), std::string::npos) << f.skipped[i].message;
  };
  expect_skip(0, "e.jpg", FrameProblem::duplicate, "same capture time, position and size as b.jpg");
  expect_skip(1, "no_gps.jpg", FrameProblem::no_gps, "no GPS position: no GPSLatitude/GPSLongitude tags");
  expect_skip(2, "no_time.jpg", FrameProblem::no_capture_time, "DateTimeOriginal '0000:00:00 00:00:00' is not a date");
  expect_skip(3, "notes.txt", FrameProblem::not_a_jpeg, "not a JPEG file");
  expect_skip(4, "truncated.jpg", FrameProblem::corrupt_jpeg, "truncated JPEG");
  for (const FrameProblem p : {FrameProblem::duplicate, FrameProblem::no_gps, FrameProblem::no_capture_time,
                               FrameProblem::not_a_jpeg, FrameProblem::corrupt_jpeg})
    EXPECT_EQ(f.skipped_count(p), 1U) << to_string(p);
  EXPECT_EQ(f.skipped_count(FrameProblem::bad_metadata), 0U);
}

TEST(ImageFolder, UtcOnlyWhenEveryFrameHasIt) {
  const fs::path dir = fresh_dir("mixed_clocks");
  // The UTC times order x before y, the camera clocks y before x.
  write_tagged_jpeg(dir / "x.jpg", 32, 24, [](auto& exif, auto& xmp) {
    camera_tags(exif, "2013:06:04 13:40:00");
    xmp["Xmp.sensefly.UTCTime"] = "2013-06-04T17:00:00";
  });
  write_tagged_jpeg(dir / "y.jpg", 32, 24, [](auto& exif, auto& xmp) {
    camera_tags(exif, "2013:06:04 13:30:00");
    xmp["Xmp.sensefly.UTCTime"] = "2013-06-04T17:10:00";
  });
  auto both = scan_image_folder(dir);
  ASSERT_TRUE(both.ok());
  EXPECT_TRUE(both.value().utc_time);
  ASSERT_EQ(both.value().frames.size(), 2U);
  EXPECT_EQ(both.value().frames[0].name, "x.jpg");
  EXPECT_TRUE(both.value().frames[0].utc_time);

  write_tagged_jpeg(dir / "z.jpg", 32, 24, [](auto& exif, auto&) { camera_tags(exif, "2013:06:04 13:35:00"); });
  auto mixed = scan_image_folder(dir);
  ASSERT_TRUE(mixed.ok());
  EXPECT_FALSE(mixed.value().utc_time);
  std::vector<std::string> names;
  for (const auto& frame : mixed.value().frames) {
    names.push_back(frame.name);
    EXPECT_FALSE(frame.utc_time);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"y.jpg", "z.jpg", "x.jpg"}));
}

TEST(ImageFolder, EmptyAndMissingFolders) {
  const auto empty = scan_image_folder(fresh_dir("empty"));
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty.value().frames.empty());
  EXPECT_TRUE(empty.value().skipped.empty());
  const fs::path missing = fs::path(::testing::TempDir()) / "strata_survey_no_such_folder";
  const auto none = scan_image_folder(missing);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message.rfind(missing.string() + ": ", 0), 0U) << none.error().message;
}

TEST(SurveyImage, GreyRgbAndAnIntegerDownscale) {
  const fs::path dir = fresh_dir("pixels");
  write_tagged_jpeg(dir / "p.jpg", 64, 48, [](auto& exif, auto&) { camera_tags(exif, "2013:06:04 13:37:29"); });
  const auto frame = read_survey_frame(dir / "p.jpg");
  ASSERT_TRUE(frame.ok()) << frame.error().message;

  const auto full = load_survey_image(frame.value());
  ASSERT_TRUE(full.ok()) << full.error().message;
  EXPECT_EQ(full.value().downscale, 1);
  EXPECT_EQ(full.value().rgb.width, 64);
  EXPECT_EQ(full.value().rgb.channels, 3);
  EXPECT_EQ(full.value().grey.channels, 1);
  EXPECT_EQ(full.value().grey.pixels.size(), 64U * 48U);
  // The ramp is red along y and blue along x (written as BGR): RGB order puts red first.
  const std::uint8_t* bottom_left = full.value().rgb.row(47);
  EXPECT_GT(bottom_left[0], 200);
  EXPECT_LT(bottom_left[2], 30);

  // 64 px to at most 30: factor 3, 21 x 16 (the 64th column is cropped), f / 3.
  const auto small = load_survey_image(frame.value(), 30);
  ASSERT_TRUE(small.ok()) << small.error().message;
  const SurveyImage& s = small.value();
  EXPECT_EQ(s.downscale, 3);
  EXPECT_EQ(s.grey.width, 21);
  EXPECT_EQ(s.grey.height, 16);
  EXPECT_EQ(s.camera.width_px, 21);
  EXPECT_NEAR(s.camera.focal_px, frame.value().camera.focal_px / 3.0, 1e-12);
  // Each pixel is its 3 x 3 block's mean.
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{10, 7}, std::pair{20, 15}}) {
    int sum = 0;
    for (int dy = 0; dy < 3; ++dy)
      for (int dx = 0; dx < 3; ++dx) sum += full.value().grey.row(3 * y + dy)[3 * x + dx];
    EXPECT_NEAR(s.grey.row(y)[x], sum / 9.0, 1.0) << x << "," << y;
  }
}

TEST(SurveyImage, TruncatedFileIsRejectedByName) {
  const fs::path dir = fresh_dir("truncated");
  write_tagged_jpeg(dir / "t.jpg", 64, 48, [](auto& exif, auto&) { camera_tags(exif, "2013:06:04 13:37:29"); });
  const auto frame = read_survey_frame(dir / "t.jpg");
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  // Cut after the scan: the tags still read, OpenCV would decode a partly grey image.
  std::vector<std::uint8_t> bytes = read_all(dir / "t.jpg");
  bytes.resize(bytes.size() - bytes.size() / 4);
  testing::write_bytes(dir / "t.jpg", bytes);
  const auto image = load_survey_image(frame.value());
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().code, core::ErrorCode::corrupt_data);
  EXPECT_EQ(image.error().message.rfind((dir / "t.jpg").string() + ": truncated JPEG", 0), 0U) << image.error().message;

  fs::remove(dir / "t.jpg");
  const auto gone = load_survey_image(frame.value());
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.error().message.rfind((dir / "t.jpg").string() + ": cannot open", 0), 0U) << gone.error().message;
}

}  // namespace
}  // namespace strata::estimator::survey
