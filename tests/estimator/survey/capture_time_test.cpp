// The capture-time strings of EXIF and XMP: the formats cameras and autopilots write, and the
// blank, zeroed and impossible values they also write.
#include <gtest/gtest.h>

#include "strata/estimator/survey/capture_time.hpp"

namespace strata::estimator::survey {
namespace {

constexpr std::int64_t kSecond = 1000000000;
// 2013-06-04 00:00:00 UTC: 15860 days after 1970-01-01.
constexpr std::int64_t kSenecaDay = 15860LL * 86400 * kSecond;

TEST(CaptureTime, ExifDateTimeIsReadAsIfUtc) {
  const auto t = parse_exif_datetime("2013:06:04 13:37:29");
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->ns, kSenecaDay + (13 * 3600 + 37 * 60 + 29) * kSecond);
  EXPECT_EQ(format_exif_datetime(*t), "2013:06:04 13:37:29");
  // EXIF Ascii values carry a terminating NUL; writers pad with spaces.
  EXPECT_EQ(parse_exif_datetime(std::string("2013:06:04 13:37:29\0", 20)), t);
  EXPECT_EQ(parse_exif_datetime("1970:01:01 00:00:00")->ns, 0);
}

TEST(CaptureTime, ExifDateTimeRejectsWhatCamerasWriteWithoutAClock) {
  EXPECT_FALSE(parse_exif_datetime("0000:00:00 00:00:00").has_value());
  EXPECT_FALSE(parse_exif_datetime("    :  :     :  :  ").has_value());
  EXPECT_FALSE(parse_exif_datetime("").has_value());
  EXPECT_FALSE(parse_exif_datetime("2013:02:30 10:00:00").has_value());
  EXPECT_FALSE(parse_exif_datetime("1899:12:31 10:00:00").has_value());  // a clock never set
  // Beyond int64 nanoseconds (found by fuzz_survey_metadata): refused, not overflowed.
  EXPECT_FALSE(parse_exif_datetime("9999:12:31 23:59:59").has_value());
  EXPECT_TRUE(parse_exif_datetime("2200:12:31 23:59:59").has_value());
  EXPECT_FALSE(parse_exif_datetime("2013:06:04 24:00:00").has_value());
  EXPECT_FALSE(parse_exif_datetime("2013-06-04 13:37:29").has_value());
  EXPECT_FALSE(parse_exif_datetime("2013:06:04 13:37:29x").has_value());
}

TEST(CaptureTime, XmpDateTimeWithFractionAndZone) {
  const std::int64_t base = kSenecaDay + (17 * 3600 + 38 * 60 + 3) * kSecond;
  EXPECT_EQ(parse_xmp_datetime("2013-06-04T17:38:03")->ns, base);
  EXPECT_EQ(parse_xmp_datetime("2013-06-04T17:38:03Z")->ns, base);
  EXPECT_EQ(parse_xmp_datetime("2013-06-04T17:38:03.25")->ns, base + kSecond / 4);
  EXPECT_EQ(parse_xmp_datetime("2013-06-04T13:38:03-04:00")->ns, base);
  EXPECT_EQ(parse_xmp_datetime("2013-06-04T19:08:03+01:30")->ns, base);
  EXPECT_FALSE(parse_xmp_datetime("2013-06-04T17:38:03.").has_value());
  EXPECT_FALSE(parse_xmp_datetime("2013-06-04 17:38:03").has_value());
  EXPECT_FALSE(parse_xmp_datetime("2013-06-04T17:38:03+4").has_value());
}

TEST(CaptureTime, GpsDateAndTimeStamps) {
  const auto t = gps_datetime("2013:06:04", 17.0, 38.0, 3.5);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->ns, kSenecaDay + (17 * 3600 + 38 * 60 + 3) * kSecond + kSecond / 2);
  EXPECT_FALSE(gps_datetime("2013:06:04", 24.0, 0.0, 0.0).has_value());
  EXPECT_FALSE(gps_datetime("2013:13:04", 1.0, 0.0, 0.0).has_value());
  EXPECT_FALSE(gps_datetime("2013:06:04", 1.0, -1.0, 0.0).has_value());
}

TEST(CaptureTime, FormatsBeforeTheEpochToo) {
  EXPECT_EQ(format_exif_datetime(core::Timestamp::from_ns(-1)), "1969:12:31 23:59:59");
  EXPECT_EQ(format_exif_datetime(*parse_exif_datetime("1955:11:05 06:15:00")), "1955:11:05 06:15:00");
}

}  // namespace
}  // namespace strata::estimator::survey
