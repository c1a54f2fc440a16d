#include "strata/estimator/stereo/euroc_dataset.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

namespace strata::estimator::stereo {

namespace {

namespace fs = std::filesystem;

core::InitError error(const std::string& what, core::ErrorCode code = core::ErrorCode::config_error) {
  return core::InitError{code, what};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string_view without_comment(std::string_view s) {
  const auto hash = s.find('#');
  return hash == std::string_view::npos ? s : s.substr(0, hash);
}

bool parse_double(std::string_view token, double& out) {
  token = trim(token);
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(out);
}

bool parse_int64(std::string_view token, std::int64_t& out) {
  token = trim(token);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto nl = text.find('\n', start);
    const auto end = nl == std::string_view::npos ? text.size() : nl;
    lines.push_back(text.substr(start, end - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  return lines;
}

// The line index of the top-level `key:`, or lines.size().
std::size_t find_key(const std::vector<std::string_view>& lines, std::string_view key) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view l = lines[i];
    if (l.size() > key.size() && l.substr(0, key.size()) == key && l[key.size()] == ':') return i;
  }
  return lines.size();
}

core::InitResult<std::string> read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return error(path + ": cannot open", core::ErrorCode::not_found);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

core::InitResult<std::string> yaml_string(const std::string& text, const std::string& key, const std::string& source) {
  const auto lines = split_lines(text);
  const std::size_t i = find_key(lines, key);
  if (i == lines.size()) return error(source + ": " + key + ": missing");
  const std::string_view value = trim(without_comment(lines[i].substr(key.size() + 1)));
  if (value.empty()) return error(source + ": " + key + ": empty (line " + std::to_string(i + 1) + ")");
  return std::string(value);
}

struct Yaml {
  std::string text, source;
  core::InitResult<std::vector<double>> numbers(const std::string& key, std::size_t count) const {
    auto values = euroc_yaml_numbers(text, key, source);
    if (!values.ok()) return values.error();
    if (values.value().size() != count) {
      return error(source + ": " + key + ": expected " + std::to_string(count) + " numbers, found " +
                   std::to_string(values.value().size()));
    }
    return values;
  }
};

core::InitResult<Yaml> load_yaml(const fs::path& path) {
  STRATA_TRY(text, read_text(path.string()));
  return Yaml{std::move(text), path.string()};
}

core::InitResult<RigidTransform> read_T_BS(const Yaml& yaml) {
  STRATA_TRY(m, yaml.numbers("T_BS", 16));
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m[static_cast<std::size_t>(4 * r + c)];
  const Mat3 R = T.topLeftCorner<3, 3>();
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9 ||
      (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0) {
    return error(yaml.source + ": T_BS: not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
  }
  RigidTransform out;
  out.q = Quat(R).normalized();
  out.t_m = T.topRightCorner<3, 1>();
  return out;
}

struct CameraCalibration {
  PinholeRadtan model;
  RigidTransform T_body_cam;
  double rate_hz = 0.0;
};

core::InitResult<CameraCalibration> read_camera_yaml(const fs::path& path) {
  STRATA_TRY(yaml, load_yaml(path));
  STRATA_TRY(model_name, yaml_string(yaml.text, "camera_model", yaml.source));
  if (model_name != "pinhole") return error(yaml.source + ": camera_model: only pinhole is supported, got '" + model_name + "'");
  STRATA_TRY(distortion_name, yaml_string(yaml.text, "distortion_model", yaml.source));
  if (distortion_name != "radial-tangential") {
    return error(yaml.source + ": distortion_model: only radial-tangential is supported, got '" + distortion_name + "'");
  }
  STRATA_TRY(resolution, yaml.numbers("resolution", 2));
  STRATA_TRY(k, yaml.numbers("intrinsics", 4));
  STRATA_TRY(d, yaml.numbers("distortion_coefficients", 4));
  STRATA_TRY(rate, yaml.numbers("rate_hz", 1));
  STRATA_TRY(T, read_T_BS(yaml));
  CameraCalibration c;
  c.model.width_px = static_cast<int>(resolution[0]);
  c.model.height_px = static_cast<int>(resolution[1]);
  if (c.model.width_px <= 0 || c.model.height_px <= 0 || c.model.width_px > 1 << 15 || c.model.height_px > 1 << 15 ||
      resolution[0] != c.model.width_px || resolution[1] != c.model.height_px) {
    return error(yaml.source + ": resolution: not two positive whole numbers up to 32768");
  }
  c.model.fx_px = k[0], c.model.fy_px = k[1], c.model.cx_px = k[2], c.model.cy_px = k[3];
  if (!(k[0] > 0.0) || !(k[1] > 0.0)) return error(yaml.source + ": intrinsics: the focal lengths must be positive");
  c.model.k1 = d[0], c.model.k2 = d[1], c.model.p1 = d[2], c.model.p2 = d[3];
  if (!(rate[0] > 0.0)) return error(yaml.source + ": rate_hz: must be positive");
  c.rate_hz = rate[0];
  c.T_body_cam = T;
  return c;
}

// Splits a csv data line; returns false when the column count differs.
bool split_columns(std::string_view line, std::size_t count, std::vector<std::string_view>& columns) {
  columns.clear();
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    columns.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return columns.size() == count;
}

struct CsvReport {
  std::uint64_t* bad_lines;
  std::vector<std::string>* warnings;
  void bad(const std::string& source, std::size_t line, const std::string& what) const {
    ++*bad_lines;
    warnings->push_back(source + ": line " + std::to_string(line) + ": " + what + "; line skipped");
  }
};

core::InitResult<std::vector<ImuSample>> read_imu_csv(const fs::path& path, const CsvReport& report) {
  STRATA_TRY(text, read_text(path.string()));
  const std::string source = path.string();
  std::vector<ImuSample> samples;
  std::vector<std::string_view> cols;
  const auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    if (!split_columns(line, 7, cols)) {
      report.bad(source, i + 1, "expected 7 columns (timestamp, 3 rates, 3 specific forces), found " + std::to_string(cols.size()));
      continue;
    }
    std::int64_t ns = 0;
    double v[6];
    bool numbers = parse_int64(cols[0], ns);
    for (std::size_t c = 0; c < 6 && numbers; ++c) numbers = parse_double(cols[c + 1], v[c]);
    if (!numbers) {
      report.bad(source, i + 1, "not a timestamp in ns and six finite numbers");
      continue;
    }
    if (!samples.empty() && ns <= samples.back().t.ns) {
      report.bad(source, i + 1, "timestamp not after the previous sample's");
      continue;
    }
    ImuSample s;
    s.t = core::Timestamp::from_ns(ns);
    s.gyro_imu_rad_s = Vec3(v[0], v[1], v[2]);
    s.accel_imu_m_s2 = Vec3(v[3], v[4], v[5]);
    samples.push_back(s);
  }
  if (samples.empty()) return error(source + ": no IMU samples", core::ErrorCode::corrupt_data);
  return samples;
}

// Stamp -> PNG path of a camera's rows whose file exists.
core::InitResult<std::map<std::int64_t, std::string>> read_camera_csv(const fs::path& camera_dir, const CsvReport& report,
                                                                      std::uint64_t& without_png) {
  const fs::path path = camera_dir / "data.csv";
  STRATA_TRY(text, read_text(path.string()));
  const std::string source = path.string();
  std::map<std::int64_t, std::string> rows;
  std::vector<std::string_view> cols;
  std::int64_t previous = 0;
  bool any = false;
  const auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    std::int64_t ns = 0;
    if (!split_columns(line, 2, cols) || !parse_int64(cols[0], ns) || cols[1].empty()) {
      report.bad(source, i + 1, "expected 'timestamp [ns],filename'");
      continue;
    }
    if (any && ns <= previous) {
      report.bad(source, i + 1, "timestamp not after the previous row's");
      continue;
    }
    previous = ns;
    any = true;
    const fs::path png = camera_dir / "data" / std::string(cols[1]);
    std::error_code ec;
    if (!fs::is_regular_file(png, ec)) {
      ++without_png;
      report.warnings->push_back(source + ": line " + std::to_string(i + 1) + ": image " + png.string() +
                                 " is missing; row skipped");
      continue;
    }
    rows.emplace(ns, png.string());
  }
  return rows;
}

}  // namespace

core::InitResult<std::vector<double>> euroc_yaml_numbers(const std::string& text, const std::string& key,
                                                         const std::string& source) {
  const auto lines = split_lines(text);
  std::size_t i = find_key(lines, key);
  if (i == lines.size()) return error(source + ": " + key + ": missing");
  const std::size_t key_line = i;
  std::string_view value = trim(without_comment(lines[i].substr(key.size() + 1)));
  if (value.empty()) {
    // A matrix: its indented `data:` entry holds the values.
    value = {};
    for (++i; i < lines.size() && !lines[i].empty() && (lines[i].front() == ' ' || lines[i].front() == '\t'); ++i) {
      const std::string_view entry = trim(lines[i]);
      if (entry.substr(0, 5) == "data:") {
        value = trim(without_comment(entry.substr(5)));
        break;
      }
    }
    if (value.empty()) return error(source + ": " + key + ": no data list (line " + std::to_string(key_line + 1) + ")");
  }
  std::string list;
  if (value.front() == '[') {
    // A flow list, possibly over several lines.
    list = std::string(value.substr(1));
    while (list.find(']') == std::string::npos) {
      if (++i >= lines.size()) return error(source + ": " + key + ": list not closed with ']' (line " + std::to_string(key_line + 1) + ")");
      list += ' ';
      list += std::string(without_comment(lines[i]));
    }
    const auto close = list.find(']');
    if (!trim(std::string_view(list).substr(close + 1)).empty()) {
      return error(source + ": " + key + ": text after the list's ']' (line " + std::to_string(key_line + 1) + ")");
    }
    list.resize(close);
  } else {
    list = std::string(value);
  }
  std::vector<double> numbers;
  std::string_view rest = list;
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view token = trim(rest.substr(0, comma));
    double v = 0.0;
    if (!parse_double(token, v)) {
      return error(source + ": " + key + ": '" + std::string(token) + "' is not a finite number (line " +
                   std::to_string(key_line + 1) + ")");
    }
    numbers.push_back(v);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return numbers;
}

core::InitResult<EurocDataset> read_euroc(const std::string& root_text) {
  fs::path root(root_text);
  std::error_code ec;
  if (fs::is_directory(root / "mav0", ec)) root /= "mav0";
  if (!fs::is_directory(root / "imu0", ec) || !fs::is_directory(root / "cam0", ec) || !fs::is_directory(root / "cam1", ec)) {
    return error("EuRoC folder " + root_text + ": no mav0/ with imu0/, cam0/ and cam1/", core::ErrorCode::not_found);
  }
  EurocDataset d;
  const CsvReport report{&d.bad_csv_lines, &d.warnings};

  STRATA_TRY(imu_yaml, load_yaml(root / "imu0" / "sensor.yaml"));
  STRATA_TRY(imu_rate, imu_yaml.numbers("rate_hz", 1));
  STRATA_TRY(gyro_density, imu_yaml.numbers("gyroscope_noise_density", 1));
  STRATA_TRY(gyro_walk, imu_yaml.numbers("gyroscope_random_walk", 1));
  STRATA_TRY(accel_density, imu_yaml.numbers("accelerometer_noise_density", 1));
  STRATA_TRY(accel_walk, imu_yaml.numbers("accelerometer_random_walk", 1));
  STRATA_TRY(T_body_imu, read_T_BS(imu_yaml));
  if (!(imu_rate[0] > 0.0)) return error(imu_yaml.source + ": rate_hz: must be positive");
  if (T_body_imu.t_m.norm() > 1e-9 || Quat::Identity().angularDistance(T_body_imu.q) > 1e-9) {
    // Everything here assumes the IMU defines the body frame, as in EuRoC.
    return error(imu_yaml.source + ": T_BS: the IMU must define the body frame (identity)", core::ErrorCode::unsupported);
  }
  d.imu.rate_hz = imu_rate[0];
  d.imu.noise.gyro_noise_density_rad_s_sqrt_hz = gyro_density[0];
  d.imu.noise.gyro_bias_random_walk_rad_s2_sqrt_hz = gyro_walk[0];
  d.imu.noise.accel_noise_density_m_s2_sqrt_hz = accel_density[0];
  d.imu.noise.accel_bias_random_walk_m_s3_sqrt_hz = accel_walk[0];
  STRATA_TRY(samples, read_imu_csv(root / "imu0" / "data.csv", report));
  d.imu.samples = std::move(samples);

  STRATA_TRY(cam0, read_camera_yaml(root / "cam0" / "sensor.yaml"));
  STRATA_TRY(cam1, read_camera_yaml(root / "cam1" / "sensor.yaml"));
  d.rig.cam0 = cam0.model;
  d.rig.cam1 = cam1.model;
  d.rig.T_body_cam0 = cam0.T_body_cam;
  d.rig.T_body_cam1 = cam1.T_body_cam;
  d.camera_rate_hz = cam0.rate_hz;

  STRATA_TRY(left, read_camera_csv(root / "cam0", report, d.rows_without_png));
  STRATA_TRY(right, read_camera_csv(root / "cam1", report, d.rows_without_png));
  for (const auto& [ns, path] : left) {
    const auto partner = right.find(ns);
    if (partner == right.end()) {
      ++d.rows_without_partner;
      continue;
    }
    d.frames.push_back(EurocStereoFrame{core::Timestamp::from_ns(ns), path, partner->second});
  }
  for (const auto& row : right) d.rows_without_partner += left.count(row.first) == 0 ? 1 : 0;
  if (d.rows_without_partner > 0) {
    d.warnings.push_back("EuRoC folder " + root_text + ": " + std::to_string(d.rows_without_partner) +
                         " image(s) without an image of the other camera at the same stamp; skipped");
  }
  if (d.frames.empty()) return error("EuRoC folder " + root_text + ": no stereo pair with both images", core::ErrorCode::not_found);
  return d;
}

}  // namespace strata::estimator::stereo
