// export_xyz_tiles: the pyramid as DIR/<z>/<x>/<y>.png, written into DIR.part and swapped in at the
// end, so a failed export leaves the previous tiles and a new one never mixes with stale tiles.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "strata/mapper/export/web_tiles_export.hpp"
#include "web_tile_pyramid.hpp"

namespace strata::mapper {

namespace {

class DirectorySink final : public exporting::WebTileSink {
 public:
  explicit DirectorySink(std::filesystem::path root) : root_(std::move(root)) {}
  bool write(int zoom, int x, int y, std::span<const std::uint8_t> png, std::string& error) override {
    const std::filesystem::path dir = root_ / std::to_string(zoom) / std::to_string(x);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::filesystem::path file = dir / (std::to_string(y) + ".png");
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    if (ec || !out) {
      error = file.string() + ": cannot write" + (ec ? ": " + ec.message() : std::string());
      return false;
    }
    return true;
  }

 private:
  std::filesystem::path root_;
};

}  // namespace

bool web_tiles_export_available() { return true; }

core::InitResult<WebTilesReport> export_xyz_tiles(TileStore& store, const std::filesystem::path& dir, const WebTilesConfig& config,
                                                  const ExportProgress& progress) {
  const std::filesystem::path partial = dir.string() + ".part";
  std::error_code ec;
  // dir is replaced as a whole: never when that would take the map (its tiles/ directory) with it.
  const std::filesystem::path out = std::filesystem::weakly_canonical(dir, ec), map = std::filesystem::weakly_canonical(store.directory(), ec);
  if (std::mismatch(out.begin(), out.end(), map.begin(), map.end()).first == out.end() ||
      std::mismatch(map.begin(), map.end(), out.begin(), out.end()).first == map.end()) {
    return core::InitError{core::ErrorCode::invalid_argument, "export " + dir.string() + ": the web tile directory would replace (or lie in) the map directory " +
                                                                  store.directory().string() + "; choose another output directory"};
  }
  std::filesystem::remove_all(partial, ec);
  std::filesystem::create_directories(partial, ec);
  if (ec) return core::InitError{core::ErrorCode::io_error, "export " + partial.string() + ": cannot create: " + ec.message()};
  DirectorySink sink(partial);
  auto report = exporting::render_web_tiles(store, config, sink, dir.string(), progress);
  if (!report.ok()) {
    std::filesystem::remove_all(partial, ec);
    return report;
  }
  std::filesystem::remove_all(dir, ec);
  std::filesystem::rename(partial, dir, ec);
  if (ec) return core::InitError{core::ErrorCode::io_error, "export " + dir.string() + ": cannot replace with " + partial.string() + ": " + ec.message()};
  return report;
}

}  // namespace strata::mapper
