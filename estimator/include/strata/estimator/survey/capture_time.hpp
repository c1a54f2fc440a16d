#pragma once
// The capture-time strings of image tags, as nanoseconds since the Unix epoch. EXIF's DateTimeOriginal
// has no zone (the camera's clock, usually local time): it is read as if it were UTC, which keeps the
// order and the intervals but not the absolute time. XMP times may carry a zone, which is applied.
#include <optional>
#include <string>
#include <string_view>

#include "strata/core/time.hpp"

namespace strata::estimator::survey {

// "YYYY:MM:DD HH:MM:SS" (EXIF DateTime*). Nothing for a blank, zeroed or impossible date.
std::optional<core::Timestamp> parse_exif_datetime(std::string_view text);

// "YYYY-MM-DDTHH:MM:SS" with an optional fraction and an optional zone ("Z" or "+HH:MM"), as XMP
// writes it (senseFly's UTCTime has neither).
std::optional<core::Timestamp> parse_xmp_datetime(std::string_view text);

// EXIF's GPSDateStamp ("YYYY:MM:DD") and GPSTimeStamp (hours, minutes, seconds), UTC by definition.
std::optional<core::Timestamp> gps_datetime(std::string_view date, double hours, double minutes, double seconds);

// A stored time back as "YYYY:MM:DD HH:MM:SS" (whole seconds, rounded down), for reports and tests.
std::string format_exif_datetime(core::Timestamp t);

}  // namespace strata::estimator::survey
