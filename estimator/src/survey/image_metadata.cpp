// One image's tags read with exiv2 (docs/survey.md). exiv2 throws on malformed input: every call into
// it is inside the try block of read_frame_metadata, so that no exception leaves this file.
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include <exiv2/exiv2.hpp>

#include "frame_metadata.hpp"
#include "strata/estimator/survey/capture_time.hpp"
#include "strata/estimator/survey/jpeg_structure.hpp"

namespace strata::estimator::survey::detail {

namespace {

namespace fs = std::filesystem;

constexpr const char* kSenseflyNs = "http://ns.sensefly.com/sensefly/1.0/";
constexpr const char* kDjiNs = "http://www.dji.com/drone-dji/1.0/";

FrameError problem(FrameProblem p, const fs::path& path, const std::string& what) {
  return FrameError{p, path.string() + ": " + what};
}

// exiv2 keeps a process-wide XMP toolkit and logs warnings about odd files to stderr; the warnings
// are muted because what matters becomes an error here, and a folder of odd files would flood the log.
void initialise_exiv2() {
  static const bool initialised = [] {
    Exiv2::LogMsg::setLevel(Exiv2::LogMsg::mute);
    return Exiv2::XmpParser::initialize();
  }();
  (void)initialised;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  std::size_t first = 0;
  while (first < s.size() && s[first] == ' ') ++first;
  return s.substr(first);
}

// A decimal number as XMP writes it ("-83.3057", DJI's "+0.00"); nothing unless the whole text is one.
std::optional<double> parse_number(std::string text) {
  text = trimmed(std::move(text));
  std::string_view v(text);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc{} || end != v.data() + v.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

const Exiv2::Exifdatum* find(const Exiv2::ExifData& exif, const char* key) {
  const auto it = exif.findKey(Exiv2::ExifKey(key));
  return it == exif.end() ? nullptr : &*it;
}

// The i-th rational of a tag as a double (unsigned or signed RATIONAL); nothing for a zero
// denominator, a missing element or another type.
std::optional<double> rational(const Exiv2::Exifdatum& d, std::size_t i) {
  const Exiv2::Value& v = d.value();
  if (const auto* u = dynamic_cast<const Exiv2::URationalValue*>(&v)) {
    if (i >= u->value_.size() || u->value_[i].second == 0) return std::nullopt;
    return static_cast<double>(u->value_[i].first) / static_cast<double>(u->value_[i].second);
  }
  if (const auto* r = dynamic_cast<const Exiv2::RationalValue*>(&v)) {
    if (i >= r->value_.size() || r->value_[i].second == 0) return std::nullopt;
    return static_cast<double>(r->value_[i].first) / static_cast<double>(r->value_[i].second);
  }
  return std::nullopt;
}

std::optional<long> integer(const Exiv2::Exifdatum* d) {
  if (d == nullptr || d->count() < 1) return std::nullopt;
  return d->toLong(0);
}

// The XMP properties of the two namespaces used, by property name. Matched on the namespace URI, not
// the prefix, which is the writer's choice.
struct XmpTags {
  std::map<std::string, std::string> sensefly, dji;
};

XmpTags xmp_tags(const Exiv2::XmpData& xmp) {
  XmpTags tags;
  for (const auto& datum : xmp) {
    std::string ns;
    try {
      ns = Exiv2::XmpProperties::ns(datum.groupName());
    } catch (const Exiv2::AnyError&) {
      continue;  // a prefix without a registered namespace: not one of ours
    }
    if (ns == kSenseflyNs) tags.sensefly[datum.tagName()] = datum.toString();
    else if (ns == kDjiNs) tags.dji[datum.tagName()] = datum.toString();
  }
  return tags;
}

// A present tag that is not a number is an error (`bad`); an absent one is just absent.
std::optional<double> xmp_number(const std::map<std::string, std::string>& tags, const char* name, std::string& bad) {
  const auto it = tags.find(name);
  if (it == tags.end()) return std::nullopt;
  const auto v = parse_number(it->second);
  if (!v && bad.empty()) bad = std::string("XMP ") + name + " '" + it->second + "' is not a number";
  return v;
}

bool plausible(const GeoTag& g) {
  return std::isfinite(g.latitude_deg) && std::isfinite(g.longitude_deg) && std::isfinite(g.altitude_m) &&
         std::fabs(g.latitude_deg) <= 90.0 && std::fabs(g.longitude_deg) <= 180.0 &&
         std::fabs(g.altitude_m) < 1.0e5 && !(g.latitude_deg == 0.0 && g.longitude_deg == 0.0);
}

// EXIF GPS: degrees, minutes, seconds as three rationals, the hemisphere in the Ref tags. `why`
// says what is missing or wrong when there is no usable position.
std::optional<GeoTag> exif_gps(const Exiv2::ExifData& exif, std::string& why) {
  const auto* lat = find(exif, "Exif.GPSInfo.GPSLatitude");
  const auto* lon = find(exif, "Exif.GPSInfo.GPSLongitude");
  if (lat == nullptr || lon == nullptr) {
    why = "no GPSLatitude/GPSLongitude tags";
    return std::nullopt;
  }
  const auto dms = [](const Exiv2::Exifdatum& d) -> std::optional<double> {
    const auto deg = rational(d, 0), min = rational(d, 1), sec = rational(d, 2);
    if (!deg || !min || !sec) return std::nullopt;
    // One division of the sum in seconds: the rounding of the summed fractions can otherwise move a
    // value that lies on a 1e-7 degree boundary across it (Seneca's IMG_0496).
    return (*deg * 3600.0 + *min * 60.0 + *sec) / 3600.0;
  };
  const auto lat_deg = dms(*lat), lon_deg = dms(*lon);
  if (!lat_deg || !lon_deg) {
    why = "GPSLatitude/GPSLongitude are not three valid rationals";
    return std::nullopt;
  }
  const auto* lat_ref = find(exif, "Exif.GPSInfo.GPSLatitudeRef");
  const auto* lon_ref = find(exif, "Exif.GPSInfo.GPSLongitudeRef");
  const std::string ns = lat_ref ? trimmed(lat_ref->toString()) : "", ew = lon_ref ? trimmed(lon_ref->toString()) : "";
  if ((ns != "N" && ns != "S") || (ew != "E" && ew != "W")) {
    why = "GPSLatitudeRef/GPSLongitudeRef '" + ns + "'/'" + ew + "' are not N or S and E or W";
    return std::nullopt;
  }
  const auto* alt = find(exif, "Exif.GPSInfo.GPSAltitude");
  const auto alt_m = alt ? rational(*alt, 0) : std::nullopt;
  if (!alt_m) {
    why = alt ? "GPSAltitude is not a valid rational" : "no GPSAltitude tag";
    return std::nullopt;
  }
  GeoTag g;
  g.latitude_deg = ns == "S" ? -*lat_deg : *lat_deg;
  g.longitude_deg = ew == "W" ? -*lon_deg : *lon_deg;
  g.altitude_m = integer(find(exif, "Exif.GPSInfo.GPSAltitudeRef")).value_or(0) == 1 ? -*alt_m : *alt_m;
  g.valid = true;
  if (!plausible(g)) {
    why = "EXIF GPS position " + std::to_string(g.latitude_deg) + ", " + std::to_string(g.longitude_deg) + ", " +
          std::to_string(g.altitude_m) + " m is out of range or 0, 0";
    return std::nullopt;
  }
  return g;
}

// Decimal degrees and metres from XMP (DJI: GpsLatitude, GpsLongitude, which some firmware spells
// GpsLongtitude, AbsoluteAltitude; senseFly: Latitude, Longitude, AltitudeWGS84).
std::optional<GeoTag> xmp_gps(const std::map<std::string, std::string>& tags, const char* lat_name,
                              std::initializer_list<const char*> lon_names, const char* alt_name, std::string& bad) {
  const auto lat = xmp_number(tags, lat_name, bad);
  std::optional<double> lon;
  for (const char* name : lon_names)
    if (!lon) lon = xmp_number(tags, name, bad);
  const auto alt = xmp_number(tags, alt_name, bad);
  if (!lat || !lon || !alt) return std::nullopt;
  GeoTag g{*lat, *lon, *alt, true};
  if (!plausible(g)) return std::nullopt;
  return g;
}

std::optional<TaggedAttitude> xmp_attitude(const std::map<std::string, std::string>& tags, const char* roll,
                                           const char* pitch, const char* yaw, AttitudeSource source, std::string& bad) {
  const auto r = xmp_number(tags, roll, bad), p = xmp_number(tags, pitch, bad), y = xmp_number(tags, yaw, bad);
  if (!r || !p || !y) return std::nullopt;
  return TaggedAttitude{*r, *p, *y, source};
}

// Focal length, and the sensor width from FocalPlaneXResolution (pixels per unit of the stored width,
// so width / resolution is the sensor width however the file was resized), else the 35 mm equivalent.
NominalCamera nominal_camera(const Exiv2::ExifData& exif, int width_px, int height_px) {
  NominalCamera c;
  c.width_px = width_px;
  c.height_px = height_px;
  const auto* focal = find(exif, "Exif.Photo.FocalLength");
  const double focal_mm = focal ? rational(*focal, 0).value_or(0.0) : 0.0;
  if (!(focal_mm > 0.0) || !std::isfinite(focal_mm)) return c;
  c.focal_length_mm = focal_mm;
  const auto* res = find(exif, "Exif.Photo.FocalPlaneXResolution");
  const double px_per_unit = res ? rational(*res, 0).value_or(0.0) : 0.0;
  // EXIF's default unit is the inch; 1 ("no absolute unit") gives no sensor size.
  const long unit = integer(find(exif, "Exif.Photo.FocalPlaneResolutionUnit")).value_or(2);
  const double mm_per_unit = unit == 2 ? 25.4 : unit == 3 ? 10.0 : unit == 4 ? 1.0 : 0.0;
  if (px_per_unit > 0.0 && std::isfinite(px_per_unit) && mm_per_unit > 0.0) {
    c.sensor_width_mm = static_cast<double>(width_px) / px_per_unit * mm_per_unit;
    c.focal_px = c.focal_length_mm * px_per_unit / mm_per_unit;
    return c;
  }
  // The 35 mm equivalent is of a 36 mm wide frame across the image's long side.
  const long focal_35mm = integer(find(exif, "Exif.Photo.FocalLengthIn35mmFilm")).value_or(0);
  if (focal_35mm > 0) c.focal_px = static_cast<double>(focal_35mm) / 36.0 * static_cast<double>(std::max(width_px, height_px));
  return c;
}

// DateTimeOriginal with SubSecTimeOriginal's digits as the fraction.
std::optional<core::Timestamp> camera_clock(const Exiv2::ExifData& exif, std::string& why) {
  const auto* original = find(exif, "Exif.Photo.DateTimeOriginal");
  if (original == nullptr) {
    why = "no DateTimeOriginal";
    return std::nullopt;
  }
  auto t = parse_exif_datetime(original->toString());
  if (!t) {
    why = "DateTimeOriginal '" + trimmed(original->toString()) + "' is not a date";
    return std::nullopt;
  }
  if (const auto* sub = find(exif, "Exif.Photo.SubSecTimeOriginal")) {
    const std::string digits = trimmed(sub->toString());
    std::int64_t ns = 0, scale = 100000000;
    bool ok = !digits.empty() && digits.size() <= 9;
    for (const char ch : digits) {
      if (ch < '0' || ch > '9') ok = false;
      else ns += (ch - '0') * scale;
      scale /= 10;
    }
    if (ok) *t += core::Duration::nanoseconds(ns);
  }
  return t;
}

// senseFly's XMP UTCTime, else EXIF's GPSDateStamp and GPSTimeStamp.
std::optional<core::Timestamp> utc_time(const Exiv2::ExifData& exif, const XmpTags& xmp, std::string& bad) {
  if (const auto it = xmp.sensefly.find("UTCTime"); it != xmp.sensefly.end()) {
    const auto t = parse_xmp_datetime(it->second);
    if (!t && bad.empty()) bad = "XMP UTCTime '" + it->second + "' is not a time";
    return t;
  }
  const auto* date = find(exif, "Exif.GPSInfo.GPSDateStamp");
  const auto* time = find(exif, "Exif.GPSInfo.GPSTimeStamp");
  if (date == nullptr || time == nullptr) return std::nullopt;
  const auto h = rational(*time, 0), m = rational(*time, 1), s = rational(*time, 2);
  const auto t = h && m && s ? gps_datetime(date->toString(), *h, *m, *s) : std::nullopt;
  if (!t && bad.empty()) bad = "GPSDateStamp/GPSTimeStamp '" + trimmed(date->toString()) + "' '" + time->toString() + "' are not a time";
  return t;
}

}  // namespace

FrameResult<std::vector<std::uint8_t>> read_file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return problem(FrameProblem::unreadable_file, path, std::string("cannot open: ") + std::strerror(errno));
  std::vector<std::uint8_t> bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) return problem(FrameProblem::unreadable_file, path, "cannot read: not a regular file");
  bytes.resize(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
    return problem(FrameProblem::unreadable_file, path, "cannot read " + std::to_string(size) + " bytes");
  return bytes;
}

FrameResult<FrameMetadata> read_frame_metadata(std::span<const std::uint8_t> bytes, const fs::path& path) {
  const auto structure = scan_jpeg_structure(bytes, path.string());
  if (!structure.ok())
    return FrameError{structure.error().code == core::ErrorCode::unsupported ? FrameProblem::not_a_jpeg : FrameProblem::corrupt_jpeg,
                      structure.error().message};
  const JpegStructure& jpeg = structure.value();

  FrameMetadata m;
  m.frame.image_path = path;
  m.frame.name = path.filename().string();
  try {
    initialise_exiv2();
    auto image = Exiv2::ImageFactory::open(bytes.data(), static_cast<long>(bytes.size()));
    image->readMetadata();
    const Exiv2::ExifData& exif = image->exifData();
    const XmpTags xmp = xmp_tags(image->xmpData());
    std::string bad;  // the first present but malformed XMP or time tag

    std::string why_no_exif_gps;
    auto gps = exif_gps(exif, why_no_exif_gps);
    if (!gps) gps = xmp_gps(xmp.dji, "GpsLatitude", {"GpsLongitude", "GpsLongtitude"}, "AbsoluteAltitude", bad);
    if (!gps) gps = xmp_gps(xmp.sensefly, "Latitude", {"Longitude"}, "AltitudeWGS84", bad);
    if (!bad.empty()) return problem(FrameProblem::bad_metadata, path, bad);
    if (!gps) return problem(FrameProblem::no_gps, path, "no GPS position: " + why_no_exif_gps);
    m.frame.gps = *gps;

    auto attitude = xmp_attitude(xmp.dji, "GimbalRollDegree", "GimbalPitchDegree", "GimbalYawDegree", AttitudeSource::dji_gimbal_xmp, bad);
    if (!attitude) attitude = xmp_attitude(xmp.dji, "FlightRollDegree", "FlightPitchDegree", "FlightYawDegree", AttitudeSource::dji_flight_xmp, bad);
    if (!attitude) attitude = xmp_attitude(xmp.sensefly, "RollAngle", "PitchAngle", "Heading", AttitudeSource::sensefly_xmp, bad);
    if (attitude) m.frame.attitude = *attitude;

    m.utc = utc_time(exif, xmp, bad);
    std::string why_no_clock;
    m.camera_clock = camera_clock(exif, why_no_clock);
    if (!bad.empty()) return problem(FrameProblem::bad_metadata, path, bad);
    if (!m.utc && !m.camera_clock) return problem(FrameProblem::no_capture_time, path, "no capture time: " + why_no_clock + " and no UTC time");

    m.frame.camera = nominal_camera(exif, jpeg.width_px, jpeg.height_px);
  } catch (const Exiv2::AnyError& e) {
    return problem(FrameProblem::bad_metadata, path, std::string("unreadable metadata: exiv2: ") + e.what());
  } catch (const std::exception& e) {
    return problem(FrameProblem::bad_metadata, path, std::string("unreadable metadata: ") + e.what());
  }
  return m;
}

}  // namespace strata::estimator::survey::detail
