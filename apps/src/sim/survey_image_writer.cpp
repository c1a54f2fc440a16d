// Renders, encodes (OpenCV) and tags (exiv2) the frames of a simulated survey image folder
// (apps/sim_survey_images.hpp). exiv2 throws on errors: every call into it is inside the try block of
// tagged_jpeg, so that no exception leaves this file.
#include <cmath>
#include <cstring>
#include <fstream>

#include <exiv2/exiv2.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "strata/apps/progress_bar.hpp"
#include "strata/apps/sim_survey_images.hpp"
#include "strata/estimator/survey/capture_time.hpp"

namespace strata::apps {

namespace {

constexpr const char* kSenseflyNs = "http://ns.sensefly.com/sensefly/1.0/";

Exiv2::URationalValue rationals(std::initializer_list<std::pair<std::uint32_t, std::uint32_t>> values) {
  Exiv2::URationalValue v;
  for (const auto& [num, den] : values) v.value_.emplace_back(num, den);
  return v;
}

// |degrees| as degrees, minutes and seconds to 1e-5 arc second (0.3 mm), summed in those units so
// that the three parts always add up.
Exiv2::URationalValue dms(double degrees) {
  constexpr std::int64_t kPerSecond = 100000;
  const std::int64_t total = std::llround(std::fabs(degrees) * 3600.0 * kPerSecond);
  const auto deg = static_cast<std::uint32_t>(total / (3600 * kPerSecond));
  const auto min = static_cast<std::uint32_t>(total / (60 * kPerSecond) % 60);
  const auto sec = static_cast<std::uint32_t>(total % (60 * kPerSecond));
  return rationals({{deg, 1}, {min, 1}, {sec, static_cast<std::uint32_t>(kPerSecond)}});
}

Exiv2::URationalValue fixed(double value, std::uint32_t denominator) {
  return rationals({{static_cast<std::uint32_t>(std::llround(value * denominator)), denominator}});
}

std::string decimal(double v, int digits) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// The tags a GNSS-tagging survey camera writes (docs/simulation.md lists them).
void tag(const SimSurveyFrame& f, const sim::WorldCameraIntrinsics& k, const SimSurveyImagesOptions& options,
         Exiv2::ExifData& exif, Exiv2::XmpData& xmp) {
  exif["Exif.Image.Make"] = "Strata";
  exif["Exif.Image.Model"] = "sim WorldCamera";
  exif["Exif.Image.Software"] = "strata sim";
  exif["Exif.GPSInfo.GPSVersionID"] = "2 3 0 0";
  exif["Exif.GPSInfo.GPSLatitudeRef"] = f.tagged.latitude_deg < 0.0 ? "S" : "N";
  exif["Exif.GPSInfo.GPSLatitude"] = dms(f.tagged.latitude_deg);
  exif["Exif.GPSInfo.GPSLongitudeRef"] = f.tagged.longitude_deg < 0.0 ? "W" : "E";
  exif["Exif.GPSInfo.GPSLongitude"] = dms(f.tagged.longitude_deg);
  exif["Exif.GPSInfo.GPSAltitudeRef"] = f.tagged.height_m < 0.0 ? "1" : "0";  // a BYTE: 1 is below sea level
  exif["Exif.GPSInfo.GPSAltitude"] = fixed(std::fabs(f.tagged.height_m), 1000);
  exif["Exif.GPSInfo.GPSMapDatum"] = "WGS-84";

  // UTC to the millisecond in the GPS stamps; the camera clock (DateTimeOriginal) set to UTC.
  const std::int64_t ms = std::llround(f.t_s * 1000.0);
  const core::Timestamp utc = core::Timestamp::from_ns((kSimUtcAtZero_s * 1000 + ms) * 1'000'000);
  const std::string when = estimator::survey::format_exif_datetime(utc);  // "YYYY:MM:DD HH:MM:SS"
  const std::int64_t ms_of_day = (kSimUtcAtZero_s % 86400) * 1000 + ms;
  exif["Exif.GPSInfo.GPSDateStamp"] = when.substr(0, 10);
  exif["Exif.GPSInfo.GPSTimeStamp"] =
      rationals({{static_cast<std::uint32_t>(ms_of_day / 3600000 % 24), 1}, {static_cast<std::uint32_t>(ms_of_day / 60000 % 60), 1},
                 {static_cast<std::uint32_t>(ms_of_day % 60000), 1000}});
  exif["Exif.Photo.DateTimeOriginal"] = when;
  char sub_second[8];
  std::snprintf(sub_second, sizeof sub_second, "%03d", static_cast<int>(ms % 1000));
  exif["Exif.Photo.SubSecTimeOriginal"] = sub_second;

  // Focal length (mm) and focal-plane resolution (pixels per cm of sensor) give fx in pixels.
  const double focal_mm = k.fx * options.pixel_pitch_um / 1000.0;
  exif["Exif.Photo.FocalLength"] = fixed(focal_mm, 1000000);
  exif["Exif.Photo.FocalPlaneXResolution"] = fixed(1.0e4 / options.pixel_pitch_um, 100000);
  exif["Exif.Photo.FocalPlaneYResolution"] = fixed(1.0e4 / options.pixel_pitch_um * k.fy / k.fx, 100000);
  exif["Exif.Photo.FocalPlaneResolutionUnit"] = std::uint16_t(3);  // cm
  exif["Exif.Photo.FocalLengthIn35mmFilm"] = std::uint16_t(std::lround(k.fx / k.width_px * 36.0));
  exif["Exif.Photo.PixelXDimension"] = std::uint32_t(k.width_px);
  exif["Exif.Photo.PixelYDimension"] = std::uint32_t(k.height_px);

  xmp["Xmp.sensefly.RollAngle"] = decimal(f.roll_deg, 4);
  xmp["Xmp.sensefly.PitchAngle"] = decimal(f.pitch_deg, 4);
  xmp["Xmp.sensefly.Heading"] = decimal(f.heading_deg, 4);
}

core::InitResult<std::vector<std::uint8_t>> tagged_jpeg(const std::vector<std::uint8_t>& jpeg, const SimSurveyFrame& f,
                                                        const sim::WorldCameraIntrinsics& k, const SimSurveyImagesOptions& options) {
  try {
    static const bool initialised = [] {
      Exiv2::XmpParser::initialize();
      Exiv2::XmpProperties::registerNs(kSenseflyNs, "sensefly");
      return true;
    }();
    (void)initialised;
    auto image = Exiv2::ImageFactory::open(jpeg.data(), static_cast<long>(jpeg.size()));
    Exiv2::ExifData exif;
    Exiv2::XmpData xmp;
    tag(f, k, options, exif, xmp);
    image->setExifData(exif);
    image->setXmpData(xmp);
    image->writeMetadata();
    Exiv2::BasicIo& io = image->io();
    io.seek(0, Exiv2::BasicIo::beg);
    const Exiv2::DataBuf buffer = io.read(static_cast<long>(io.size()));
    return std::vector<std::uint8_t>(buffer.pData_, buffer.pData_ + buffer.size_);
  } catch (const std::exception& e) {
    return core::InitError{core::ErrorCode::io_error, f.file + ": cannot tag: exiv2: " + e.what()};
  }
}

}  // namespace

bool sim_survey_images_available() { return true; }

core::InitResult<SimSurveyImagesSummary> write_sim_survey_images(const SimScenario& scenario,
                                                                 const SimSurveyImagesOptions& options, std::FILE* log) {
  if (options.jpeg_quality < 1 || options.jpeg_quality > 100 || !(options.pixel_pitch_um > 0.0)) {
    return core::InitError{core::ErrorCode::config_error, "sim images: JPEG quality must be 1..100 and the pixel pitch positive"};
  }
  const sim::WorldCameraConfig camera_config = sim_survey_camera(scenario);
  STRATA_TRY(frames, plan_sim_survey_frames(scenario, camera_config, options));
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) return core::InitError{core::ErrorCode::io_error, options.out_dir.string() + ": cannot create: " + ec.message()};

  sim::WorldCamera camera(camera_config, nullptr);
  const sim::WorldCameraIntrinsics& k = camera_config.intrinsics;
  std::vector<std::byte> rgb(static_cast<std::size_t>(k.width_px) * static_cast<std::size_t>(k.height_px) * 3);
  cv::Mat bgr;
  std::vector<std::uint8_t> jpeg;
  SimSurveyImagesSummary summary;
  double sum_h2 = 0.0, sum_v2 = 0.0;
  {
    ProgressBar progress("images");
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const SimSurveyFrame& f = frames[i];
      camera.render(rgb, core::Timestamp::from_seconds(f.t_s), i);
      cv::cvtColor(cv::Mat(k.height_px, k.width_px, CV_8UC3, rgb.data()), bgr, cv::COLOR_RGB2BGR);
      if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality})) {
        return core::InitError{core::ErrorCode::io_error, f.file + ": OpenCV could not encode the JPEG"};
      }
      STRATA_TRY(bytes, tagged_jpeg(jpeg, f, k, options));
      const std::filesystem::path path = options.out_dir / f.file;
      std::ofstream out(path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
      out.close();
      if (!out) return core::InitError{core::ErrorCode::io_error, path.string() + ": cannot write"};
      summary.bytes += bytes.size();
      ++summary.frames;
      sum_h2 += f.gnss_error_enu_m.head<2>().squaredNorm();
      sum_v2 += f.gnss_error_enu_m.z() * f.gnss_error_enu_m.z();
      progress.update(static_cast<double>(i + 1) / static_cast<double>(frames.size()));
    }
  }
  const auto n = static_cast<double>(frames.size());
  summary.gnss_rms_horizontal_m = std::sqrt(sum_h2 / n);
  summary.gnss_rms_vertical_m = std::sqrt(sum_v2 / n);
  summary.truth_path = options.out_dir / "truth" / "cameras.csv";
  STRATA_CHECK(write_sim_survey_truth(summary.truth_path, scenario, camera_config, options, frames));
  std::fprintf(log, "sim images: %zu frames of %s %s (seed %llu) into %s, %.1f MB; GNSS error added RMS %.2f m horizontal, %.2f m vertical\n",
               summary.frames, scenario.world_name().c_str(), scenario.flight_name().c_str(),
               static_cast<unsigned long long>(options.seed), options.out_dir.string().c_str(), static_cast<double>(summary.bytes) / 1e6,
               summary.gnss_rms_horizontal_m, summary.gnss_rms_vertical_m);
  return summary;
}

}  // namespace strata::apps
