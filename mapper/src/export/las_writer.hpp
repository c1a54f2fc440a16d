#pragma once
// A LAS 1.4 file of point data record format 7 (x, y, z as scaled int32, RGB, GPS time), written
// by hand from the ASPRS specification (R15): the 375-byte public header, an optional OGC WKT
// coordinate system record (VLR "LASF_Projection" 2112), then the points, streamed. The point count
// and the bounds are only known at the end, so finish() rewrites the header in place.
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "strata/core/status.hpp"

namespace strata::mapper::exporting {

struct LasLayout {
  std::array<double, 3> offset_m{};    // chosen by the caller so that every coordinate fits int32 at `scale_m`
  double scale_m = 0.001;
  std::string wkt;                     // empty: no CRS record (local frame)
  std::uint16_t creation_day_of_year = 1, creation_year = 2000;  // GMT
};

struct LasSummary {
  std::uint64_t points = 0;
  std::array<double, 3> min_m{}, max_m{};  // of the written (quantised) coordinates
};

class LasWriter {
 public:
  static core::InitResult<std::unique_ptr<LasWriter>> create(const std::filesystem::path& path, const LasLayout& layout);
  ~LasWriter();
  LasWriter(const LasWriter&) = delete;
  LasWriter& operator=(const LasWriter&) = delete;

  // False (nothing written) when a coordinate does not fit the int32 range around the offsets. A failed
  // write is reported by finish().
  bool add(double x_m, double y_m, double z_m, const std::array<std::uint8_t, 3>& rgb);
  core::InitResult<LasSummary> finish();

 private:
  LasWriter(std::filesystem::path path, std::FILE* file, const LasLayout& layout);
  std::vector<std::uint8_t> header() const;

  std::filesystem::path path_;
  std::FILE* file_;
  LasLayout layout_;
  LasSummary summary_;
  std::array<std::int32_t, 3> min_{}, max_{};
  std::uint32_t point_offset_ = 0;
  bool write_failed_ = false;
};

}  // namespace strata::mapper::exporting
