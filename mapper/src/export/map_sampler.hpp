#pragma once
// Reads a map directory's layers at arbitrary map-frame points, for exports that resample the grid
// (GeoTIFF in UTM, web tiles in Web Mercator). Tiles come through the TileStore into a small LRU cache,
// so memory is cache_tiles tiles (1.38 MiB each) whatever the map's size; exports visit the output in
// blocks so that consecutive samples stay within a few tiles. A tile that fails to load is counted
// once and reads as unobserved from then on.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <vector>

#include "strata/mapper/tile_store.hpp"

namespace strata::mapper::exporting {

// The outer edges of the stored tiles, map frame, metres.
struct EnuBox {
  double x_min_m = 0.0, y_min_m = 0.0, x_max_m = 0.0, y_max_m = 0.0;
};

class MapSampler {
 public:
  static constexpr std::size_t kDefaultCacheTiles = 8;
  explicit MapSampler(TileStore& store, std::size_t cache_tiles = kDefaultCacheTiles);
  MapSampler(const MapSampler&) = delete;
  MapSampler& operator=(const MapSampler&) = delete;

  std::size_t tiles() const { return keys_.size(); }
  std::size_t tiles_damaged() const { return tiles_damaged_; }
  EnuBox bounds() const;  // only when tiles() > 0

  // The DSM height (map frame z) at (x, y): bilinear between the four cell centres around the point
  // when all four are observed, else the value of the cell containing the point if it is observed,
  // else NaN.
  double height_m(double x_m, double y_m);
  // The orthophoto colour at (x, y): bilinear over those of the four cells around the point that have
  // colour, provided the cell containing the point has; false (and rgb untouched) otherwise.
  bool colour(double x_m, double y_m, std::array<std::uint8_t, 3>& rgb);

 private:
  struct Cached {
    TileKey key;
    std::unique_ptr<Tile> tile;
    std::uint64_t last_use = 0;
  };
  enum class Stored : std::uint8_t { yes, damaged };
  // nullptr for a tile that was never stored or failed to load.
  const Tile* tile(TileKey key);
  // The four cells around (x, y) and the bilinear weights; `inside` is the index (0..3) of the cell
  // containing the point.
  struct Neighbourhood {
    std::array<const Tile*, 4> tile{};
    std::array<int, 4> offset{};
    std::array<double, 4> weight{};
    int inside = 0;
  };
  const Neighbourhood& neighbourhood(double x_m, double y_m);

  TileStore& store_;
  GridGeometry geometry_;
  std::vector<TileKey> keys_;
  std::unordered_map<TileKey, Stored, TileKeyHash> stored_;
  std::vector<Cached> cache_;  // never resized: last_ points into it
  Cached* last_ = nullptr;     // the entry the previous lookup found
  double last_x_m_ = std::numeric_limits<double>::quiet_NaN(), last_y_m_ = std::numeric_limits<double>::quiet_NaN();
  Neighbourhood last_neighbourhood_;  // of (last_x_m_, last_y_m_)
  double inv_resolution_;
  std::uint64_t clock_ = 0;
  std::size_t tiles_damaged_ = 0;
};

}  // namespace strata::mapper::exporting
