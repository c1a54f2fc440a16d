#include "map_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::mapper::exporting {

MapSampler::MapSampler(TileStore& store, std::size_t cache_tiles)
    : store_(store), geometry_(store.geometry()), keys_(store.list_tiles()), cache_(std::max<std::size_t>(cache_tiles, 4)),
      inv_resolution_(1.0 / geometry_.resolution_m) {
  for (const TileKey& k : keys_) stored_.emplace(k, Stored::yes);
}

EnuBox MapSampler::bounds() const {
  std::int32_t ix_min = keys_.front().ix, ix_max = ix_min, iy_min = keys_.front().iy, iy_max = iy_min;
  for (const TileKey& k : keys_) {
    ix_min = std::min(ix_min, k.ix);
    ix_max = std::max(ix_max, k.ix);
    iy_min = std::min(iy_min, k.iy);
    iy_max = std::max(iy_max, k.iy);
  }
  const double edge = geometry_.tile_edge_m();
  return {ix_min * edge, iy_min * edge, (ix_max + 1.0) * edge, (iy_max + 1.0) * edge};
}

const Tile* MapSampler::tile(TileKey key) {
  ++clock_;
  // Consecutive samples are nearly always in the tile of the previous one.
  if (last_ != nullptr && last_->key == key) {
    last_->last_use = clock_;
    return last_->tile.get();
  }
  for (Cached& c : cache_) {
    if (c.tile && c.key == key) {
      c.last_use = clock_;
      last_ = &c;
      return c.tile.get();
    }
  }
  const auto it = stored_.find(key);
  if (it == stored_.end() || it->second == Stored::damaged) return nullptr;
  Cached& victim = *std::min_element(cache_.begin(), cache_.end(), [](const Cached& a, const Cached& b) {
    if (!a.tile || !b.tile) return !a.tile && b.tile;  // empty slots first
    return a.last_use < b.last_use;
  });
  if (last_ == &victim) last_ = nullptr;
  if (!victim.tile) victim.tile = std::make_unique<Tile>();
  if (store_.read(key, *victim.tile) != TileLoad::loaded) {
    // The store reported it (and set the file aside); it stays unobserved for the rest of the export.
    it->second = Stored::damaged;
    ++tiles_damaged_;
    victim.tile.reset();
    return nullptr;
  }
  victim.key = key;
  victim.last_use = clock_;
  last_ = &victim;
  return victim.tile.get();
}

const MapSampler::Neighbourhood& MapSampler::neighbourhood(double x_m, double y_m) {
  // The exports ask for the colour at the point whose height they just sampled: no tile was loaded
  // (or evicted) since, so the same cells serve.
  if (x_m == last_x_m_ && y_m == last_y_m_) return last_neighbourhood_;
  last_x_m_ = x_m;
  last_y_m_ = y_m;
  Neighbourhood& n = last_neighbourhood_;
  // Cell centres sit at (i + 0.5) * res: the four around the point start at floor(x / res - 0.5).
  const double u = x_m * inv_resolution_ - 0.5, v = y_m * inv_resolution_ - 0.5;
  const CellIndex c0{floor_to_int(u), floor_to_int(v)};
  const double fu = u - static_cast<double>(c0.i), fv = v - static_cast<double>(c0.j);
  const TileKey first = tile_of(c0);
  const Tile* first_tile = tile(first);
  const int first_offset = offset_in_tile(c0);
  // All four in the first cell's tile unless it is on the tile's last column or row.
  const bool one_tile = first_offset % kTileEdgeCells != kTileEdgeCells - 1 && first_offset / kTileEdgeCells != kTileEdgeCells - 1;
  for (int k = 0; k < 4; ++k) {
    const auto s = static_cast<std::size_t>(k);
    if (one_tile) {
      n.tile[s] = first_tile;
      n.offset[s] = first_offset + (k & 1) + (k >> 1) * kTileEdgeCells;
    } else {
      const CellIndex c{c0.i + (k & 1), c0.j + (k >> 1)};
      const TileKey key = tile_of(c);
      n.tile[s] = key == first ? first_tile : tile(key);
      n.offset[s] = offset_in_tile(c);
    }
    n.weight[s] = ((k & 1) != 0 ? fu : 1.0 - fu) * ((k >> 1) != 0 ? fv : 1.0 - fv);
  }
  n.inside = (fu >= 0.5 ? 1 : 0) + (fv >= 0.5 ? 2 : 0);
  return n;
}

double MapSampler::height_m(double x_m, double y_m) {
  if (!geometry_.in_range(x_m, y_m)) return std::numeric_limits<double>::quiet_NaN();
  const Neighbourhood& n = neighbourhood(x_m, y_m);
  double sum = 0.0;
  int observed = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const Tile* t = n.tile[k];
    const auto o = static_cast<std::size_t>(n.offset[k]);
    if (t == nullptr || t->elevation.count[o] == 0) continue;
    sum += n.weight[k] * static_cast<double>(t->elevation.height_m[o]);
    ++observed;
  }
  if (observed == 4) return sum;
  const auto in = static_cast<std::size_t>(n.inside);
  const Tile* t = n.tile[in];
  const auto o = static_cast<std::size_t>(n.offset[in]);
  if (t != nullptr && t->elevation.count[o] > 0) return static_cast<double>(t->elevation.height_m[o]);
  return std::numeric_limits<double>::quiet_NaN();
}

bool MapSampler::colour(double x_m, double y_m, std::array<std::uint8_t, 3>& rgb) {
  if (!geometry_.in_range(x_m, y_m)) return false;
  const Neighbourhood& n = neighbourhood(x_m, y_m);
  auto coloured = [&](std::size_t k) { return n.tile[k] != nullptr && n.tile[k]->ortho.nadir_quality[static_cast<std::size_t>(n.offset[k])] > 0; };
  if (!coloured(static_cast<std::size_t>(n.inside))) return false;
  std::array<double, 3> sum{};
  double weight = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    if (!coloured(k)) continue;
    const std::uint8_t* c = &n.tile[k]->ortho.rgb[3 * static_cast<std::size_t>(n.offset[k])];
    for (std::size_t b = 0; b < 3; ++b) sum[b] += n.weight[k] * c[b];
    weight += n.weight[k];
  }
  // The inside cell's weight is at least 1/4, so weight > 0.
  // Rounded half up (the mean of values in 0..255 is never negative): lround is a libm call.
  for (std::size_t b = 0; b < 3; ++b) rgb[b] = static_cast<std::uint8_t>(std::min(sum[b] / weight, 255.0) + 0.5);
  return true;
}

}  // namespace strata::mapper::exporting
