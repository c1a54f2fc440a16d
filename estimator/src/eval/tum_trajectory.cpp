#include "strata/estimator/eval/tum_trajectory.hpp"

#include "strata/estimator/eval/text_records.hpp"

#include <array>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace strata::estimator::eval {

namespace {

constexpr std::array<const char*, 8> kColumnNames = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

std::string line_error(const std::string& source, std::size_t line, const std::string& what) {
  return "trajectory " + source + ": line " + std::to_string(line) + ": " + what;
}

}  // namespace

core::InitResult<Trajectory> parse_tum(std::string_view text, const std::string& source) {
  Trajectory poses;
  std::size_t line_number = 0;
  std::size_t previous_line = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    ++line_number;

    std::array<std::string_view, 8> tokens;
    std::size_t count = 0;
    std::size_t i = 0;
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i == line.size() || line[i] == '#') continue;
    while (i < line.size()) {
      const std::size_t start = i;
      while (i < line.size() && !is_separator(line[i])) ++i;
      if (count < tokens.size()) tokens[count] = line.substr(start, i - start);
      ++count;
      while (i < line.size() && is_separator(line[i])) ++i;
    }
    if (count != tokens.size()) {
      return core::InitError{core::ErrorCode::corrupt_data,
                             line_error(source, line_number,
                                        "expected 8 numbers (timestamp tx ty tz qx qy qz qw), found " +
                                            std::to_string(count))};
    }

    std::array<double, 8> values{};
    for (std::size_t k = 0; k < tokens.size(); ++k) {
      const std::string_view token = tokens[k];
      const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), values[k]);
      if (ec != std::errc{} || ptr != token.data() + token.size()) {
        return core::InitError{core::ErrorCode::corrupt_data,
                               line_error(source, line_number,
                                          std::string(kColumnNames[k]) + " is not a number ('" +
                                              std::string(token) + "')")};
      }
      if (!std::isfinite(values[k])) {
        return core::InitError{core::ErrorCode::corrupt_data,
                               line_error(source, line_number,
                                          std::string(kColumnNames[k]) + " is not finite ('" +
                                              std::string(token) + "')")};
      }
    }

    std::int64_t time_ns = 0;
    if (!plain_decimal_ns(tokens[0], time_ns)) {
      if (std::fabs(values[0]) > static_cast<double>(kMaxStampSeconds)) {
        return core::InitError{core::ErrorCode::corrupt_data,
                               line_error(source, line_number,
                                          "timestamp " + std::string(tokens[0]) + " is out of range")};
      }
      time_ns = core::Duration::from_seconds(values[0]).ns;
    }
    const core::Timestamp time = core::Timestamp::from_ns(time_ns);
    if (!poses.empty() && time <= poses.back().time) {
      return core::InitError{core::ErrorCode::corrupt_data,
                             line_error(source, line_number,
                                        "timestamp " + std::string(tokens[0]) + " is not after the previous one (" +
                                            format_seconds(poses.back().time) + " on line " +
                                            std::to_string(previous_line) + ")")};
    }

    // TUM order is qx qy qz qw; Eigen's constructor takes w first.
    Quat q(values[7], values[4], values[5], values[6]);
    const double norm = q.norm();
    if (norm == 0.0) {
      return core::InitError{core::ErrorCode::corrupt_data,
                             line_error(source, line_number, "zero quaternion (qx qy qz qw all 0)")};
    }
    if (std::fabs(norm - 1.0) > kQuaternionNormTolerance) {
      char what[96];
      std::snprintf(what, sizeof what, "quaternion is not unit (norm %.6g)", norm);
      return core::InitError{core::ErrorCode::corrupt_data, line_error(source, line_number, what)};
    }
    q.coeffs() /= norm;
    poses.push_back(StampedPose{time, Vec3(values[1], values[2], values[3]), q});
    previous_line = line_number;
  }
  if (poses.empty()) {
    return core::InitError{core::ErrorCode::corrupt_data, "trajectory " + source + ": no poses in the file"};
  }
  return poses;
}

core::InitResult<Trajectory> read_tum(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return core::InitError{core::ErrorCode::invalid_argument, "trajectory " + path + ": is a directory, not a file"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::os_error("trajectory " + path, "open", errno, core::ErrorCode::not_found);
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) return core::os_error("trajectory " + path, "read", errno);
  return parse_tum(content.str(), path);
}

std::string format_tum(const Trajectory& trajectory) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char numbers[192];
  for (const StampedPose& pose : trajectory) {
    const Vec3& p = pose.p_world_body_m;
    const Quat& q = pose.q_world_body;
    std::snprintf(numbers, sizeof numbers, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.x(), p.y(), p.z(), q.x(),
                  q.y(), q.z(), q.w());
    out += format_seconds(pose.time);
    out += numbers;
  }
  return out;
}

core::InitStatus write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return core::os_error("trajectory " + path, "open for writing", errno);
  out << format_tum(trajectory);
  out.flush();
  if (!out) return core::os_error("trajectory " + path, "write", errno);
  return core::Ok{};
}

}  // namespace strata::estimator::eval
