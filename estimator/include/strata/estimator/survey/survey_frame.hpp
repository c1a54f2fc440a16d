#pragma once
// What the survey pipeline knows of one aerial frame before any image processing: where the file is,
// when it was taken, where the GNSS said the camera was, what the autopilot said its attitude was,
// and the camera's nominal intrinsics from the EXIF. A folder of geotagged JPEGs and the daemon's
// gimbal camera both produce these (docs/survey.md).
#include <cstdint>
#include <filesystem>
#include <string>

#include "strata/core/time.hpp"

namespace strata::estimator::survey {

// WGS84 geodetic position of the camera as tagged. The vertical datum of tags is rarely stated
// (Seneca's GPSAltitude is ellipsoidal by every sign, its README says); it is kept as tagged.
struct GeoTag {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
  bool valid = false;
};

// Where a tagged attitude came from: it decides the convention it is read in.
enum class AttitudeSource : std::uint8_t {
  none,
  sensefly_xmp,     // sensefly:RollAngle/PitchAngle/Heading of senseFly autopilots: the airframe's, camera fixed nadir
  dji_gimbal_xmp,   // drone-dji:GimbalRoll/Pitch/YawDegree: the camera's own
  dji_flight_xmp,   // drone-dji:FlightRoll/Pitch/YawDegree only: the airframe's
};

// Attitude as tagged, in degrees, in the source's convention (yaw/heading clockwise from north).
struct TaggedAttitude {
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;
  AttitudeSource source = AttitudeSource::none;
};

// Nominal intrinsics from EXIF: focal length and sensor size give the focal length in pixels of the
// stored image (FocalPlaneXResolution is per the stored width, so a resized file still gives the right
// ratio). A starting value for self-calibration: no principal point or distortion is known.
struct NominalCamera {
  int width_px = 0;
  int height_px = 0;
  double focal_length_mm = 0.0;
  double sensor_width_mm = 0.0;   // 0 when the EXIF does not give it
  double focal_px = 0.0;          // 0 when it cannot be derived
};

struct SurveyFrame {
  std::filesystem::path image_path;
  std::string name;                 // the file name, for messages and reports
  core::Timestamp capture_time;     // UTC nanoseconds since the Unix epoch when utc_time is true
  bool utc_time = false;            // false: the camera's local clock, only the order is meaningful
  GeoTag gps;
  TaggedAttitude attitude;
  NominalCamera camera;
};

}  // namespace strata::estimator::survey
