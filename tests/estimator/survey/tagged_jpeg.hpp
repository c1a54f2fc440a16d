#pragma once
// Test JPEGs: pixels encoded by OpenCV, tags written by exiv2 afterwards, as a camera's would be.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <exiv2/exiv2.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace strata::estimator::survey::testing {

namespace fs = std::filesystem;

inline std::vector<std::uint8_t> encode_jpeg(const cv::Mat& bgr) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
  return bytes;
}

inline void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A width x height JPEG (a horizontal ramp over blue-green-red columns) with the tags `tag` sets.
inline void write_tagged_jpeg(const fs::path& path, int width, int height,
                              const std::function<void(Exiv2::ExifData&, Exiv2::XmpData&)>& tag) {
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x * 255 / width), 128, static_cast<uchar>(y * 255 / height));
  write_bytes(path, encode_jpeg(bgr));
  Exiv2::XmpParser::initialize();
  Exiv2::XmpProperties::registerNs("http://www.dji.com/drone-dji/1.0/", "drone-dji");
  Exiv2::XmpProperties::registerNs("http://ns.sensefly.com/sensefly/1.0/", "sensefly");
  auto image = Exiv2::ImageFactory::open(path.string());
  image->readMetadata();
  Exiv2::ExifData exif;
  Exiv2::XmpData xmp;
  tag(exif, xmp);
  image->setExifData(exif);
  image->setXmpData(xmp);
  image->writeMetadata();
}

// The EXIF a GNSS-tagging camera writes: 41°02'04.8" S 83°18'20.6" W, 281.692 m, 4.3 mm and a
// focal-plane resolution of 7377.04918 px/inch, DateTimeOriginal `local_time`.
inline void camera_tags(Exiv2::ExifData& exif, const std::string& local_time) {
  exif["Exif.GPSInfo.GPSLatitudeRef"] = "S";
  exif["Exif.GPSInfo.GPSLatitude"] = "41/1 2/1 30093/6250";
  exif["Exif.GPSInfo.GPSLongitudeRef"] = "W";
  exif["Exif.GPSInfo.GPSLongitude"] = "83/1 18/1 36832/1787";
  exif["Exif.GPSInfo.GPSAltitude"] = "404228/1435";
  exif["Exif.Photo.FocalLength"] = "4300/1000";
  exif["Exif.Photo.FocalPlaneXResolution"] = "450000/61";
  exif["Exif.Photo.FocalPlaneResolutionUnit"] = uint16_t(2);
  exif["Exif.Photo.DateTimeOriginal"] = local_time;
}

}  // namespace strata::estimator::survey::testing
