#include "strata/mapper/export/mesh_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "map_projection.hpp"
#include "obj_writer.hpp"
#include "terrain_triangulation.hpp"
#include "texture_png.hpp"
#include "utm_wkt.hpp"

namespace strata::mapper {

namespace {

using core::ErrorCode;
using exporting::LatticePoint;

constexpr std::size_t kMaxGridCells = std::size_t{1} << 30;  // 4 GiB of heights
constexpr double kMinTolerance_m = 0.01;
constexpr double kSigmaBin_m = 0.001;
constexpr std::size_t kSigmaBins = 2000;
constexpr std::uint8_t kNoColour = 128;
// Progress, in thousandths: loading, triangulation, writing the OBJ, the texture.
constexpr std::size_t kProgressTotal = 1000, kLoaded = 150, kTriangulated = 800, kWritten = 850;

core::InitError error(ErrorCode code, const std::filesystem::path& path, const std::string& what) {
  return core::InitError{code, "export " + path.string() + ": " + what};
}

// The DSM of the stored tiles' bounding box, one float a cell (NaN: never observed).
struct DsmGrid {
  CellIndex first;  // the grid's cell (0, 0)
  std::size_t width = 0, height = 0;
  std::vector<float> heights_m;
  // The observed cells' bounding box, in grid cells (inclusive).
  std::int32_t i_lo = std::numeric_limits<std::int32_t>::max(), j_lo = std::numeric_limits<std::int32_t>::max(), i_hi = -1, j_hi = -1;
  std::size_t observed = 0;
  std::vector<std::size_t> sigma_histogram = std::vector<std::size_t>(kSigmaBins + 1, 0);

  double median_sigma_m() const {
    std::size_t seen = 0;
    for (std::size_t b = 0; b < sigma_histogram.size(); ++b) {
      seen += sigma_histogram[b];
      if (2 * seen >= observed) return (static_cast<double>(b) + 0.5) * kSigmaBin_m;
    }
    return 0.0;
  }
};

struct TileBox {
  std::int32_t ix_min = 0, iy_min = 0, ix_max = 0, iy_max = 0;
};

TileBox box_of(const std::vector<TileKey>& keys) {
  TileBox b{keys.front().ix, keys.front().iy, keys.front().ix, keys.front().iy};
  for (const TileKey& k : keys) {
    b.ix_min = std::min(b.ix_min, k.ix);
    b.iy_min = std::min(b.iy_min, k.iy);
    b.ix_max = std::max(b.ix_max, k.ix);
    b.iy_max = std::max(b.iy_max, k.iy);
  }
  return b;
}

void load_tile(const TileKey key, const Tile& tile, DsmGrid& grid) {
  const CellIndex first = first_cell(key);
  const auto col0 = static_cast<std::int32_t>(first.i - grid.first.i), row0 = static_cast<std::int32_t>(first.j - grid.first.j);
  for (int r = 0; r < kTileEdgeCells; ++r) {
    float* out = grid.heights_m.data() + static_cast<std::size_t>(row0 + r) * grid.width + static_cast<std::size_t>(col0);
    for (int c = 0; c < kTileEdgeCells; ++c) {
      const auto k = static_cast<std::size_t>(r * kTileEdgeCells + c);
      if (tile.elevation.count[k] == 0) continue;
      out[c] = tile.elevation.height_m[k];
      ++grid.observed;
      grid.i_lo = std::min(grid.i_lo, col0 + c);
      grid.i_hi = std::max(grid.i_hi, col0 + c);
      grid.j_lo = std::min(grid.j_lo, row0 + r);
      grid.j_hi = std::max(grid.j_hi, row0 + r);
      const double sigma = std::sqrt(std::max(0.0, static_cast<double>(tile.elevation.variance_m2[k])));
      ++grid.sigma_histogram[std::min(kSigmaBins, static_cast<std::size_t>(sigma / kSigmaBin_m))];
    }
  }
}

// The texture's extent in map cells: texels of `cells` x `cells` cells from (i0, j0), aligned so that
// every texel lies in one tile.
struct TextureGrid {
  std::int64_t i0 = 0, j0 = 0;
  int cells = 1;
  int width_px = 0, height_px = 0;
};

TextureGrid texture_grid(std::int64_t i_lo, std::int64_t j_lo, std::int64_t i_hi, std::int64_t j_hi, int max_px) {
  TextureGrid t;
  auto fits = [&](int cells) {
    const std::int64_t i0 = floor_div(i_lo, cells) * cells, j0 = floor_div(j_lo, cells) * cells;
    return (i_hi + 1 - i0 + cells - 1) / cells <= max_px && (j_hi + 1 - j0 + cells - 1) / cells <= max_px;
  };
  while (t.cells < kTileEdgeCells && !fits(t.cells)) t.cells *= 2;
  t.i0 = floor_div(i_lo, t.cells) * t.cells;
  t.j0 = floor_div(j_lo, t.cells) * t.cells;
  t.width_px = static_cast<int>((i_hi + 1 - t.i0 + t.cells - 1) / t.cells);
  t.height_px = static_cast<int>((j_hi + 1 - t.j0 + t.cells - 1) / t.cells);
  return t;
}

// Each texel the mean colour of the coloured cells under it, grey where none is; rows from the north.
void paint_tile(const TileKey key, const Tile& tile, const TextureGrid& t, std::vector<std::uint8_t>& rgb) {
  const CellIndex first = first_cell(key);
  const int per_edge = kTileEdgeCells / t.cells;
  std::vector<std::array<std::uint32_t, 4>> sums(static_cast<std::size_t>(per_edge * per_edge), {0, 0, 0, 0});
  for (int k = 0; k < kTileCellCount; ++k) {
    const auto c = static_cast<std::size_t>(k);
    if (tile.ortho.nadir_quality[c] == 0) continue;
    auto& s = sums[static_cast<std::size_t>((k / kTileEdgeCells / t.cells) * per_edge + (k % kTileEdgeCells) / t.cells)];
    for (std::size_t b = 0; b < 3; ++b) s[b] += tile.ortho.rgb[3 * c + b];
    ++s[3];
  }
  for (int ty = 0; ty < per_edge; ++ty) {
    const std::int64_t py = (first.j - t.j0) / t.cells + ty;  // texel row from the south
    if (py < 0 || py >= t.height_px) continue;
    for (int tx = 0; tx < per_edge; ++tx) {
      const std::int64_t px = (first.i - t.i0) / t.cells + tx;
      if (px < 0 || px >= t.width_px) continue;
      const auto& s = sums[static_cast<std::size_t>(ty * per_edge + tx)];
      std::uint8_t* out = rgb.data() + 3 * (static_cast<std::size_t>(t.height_px - 1 - py) * static_cast<std::size_t>(t.width_px) +
                                            static_cast<std::size_t>(px));
      for (std::size_t b = 0; b < 3; ++b)
        out[b] = s[3] == 0 ? kNoColour : static_cast<std::uint8_t>((s[b] + s[3] / 2) / s[3]);
    }
  }
}

bool write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Asks the texturer for every triangle: a textured one gets its own three uv entries and the view's
// material (materials 1.., named after the views' images, in the order first used). Returns the views
// used, in material order.
core::InitResult<std::vector<std::uint32_t>> texture_from_views(const MeshViewTexturer& texturer, const std::vector<Eigen::Vector3d>& p_map_m,
                                                                 exporting::ObjMesh& obj) {
  obj.triangle_uv = obj.triangles;  // the orthophoto's uv: one per vertex, same index
  obj.triangle_material.assign(obj.triangles.size(), 0);
  std::vector<std::uint32_t> views;
  std::unordered_map<std::uint32_t, std::uint32_t> material_of_view;
  ViewTexture t;
  for (std::size_t n = 0; n < obj.triangles.size(); ++n) {
    const auto& tri = obj.triangles[n];
    if (!texturer.texture({p_map_m[static_cast<std::size_t>(tri[0])], p_map_m[static_cast<std::size_t>(tri[1])],
                           p_map_m[static_cast<std::size_t>(tri[2])]},
                          t)) {
      continue;
    }
    auto [it, inserted] = material_of_view.try_emplace(t.view, static_cast<std::uint32_t>(obj.materials.size()));
    if (inserted) {
      views.push_back(t.view);
      const std::string name = texturer.image_name(t.view);
      obj.materials.push_back({"view_" + name.substr(0, name.rfind('.')), name});
    }
    obj.triangle_material[n] = it->second;
    if (obj.uv.size() + 3 > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      return core::InitError{ErrorCode::capacity_exceeded, "export mesh: more texture coordinates than an OBJ index holds"};
    for (std::size_t k = 0; k < 3; ++k) {
      obj.triangle_uv[n][k] = static_cast<std::int32_t>(obj.uv.size());
      obj.uv.push_back(t.uv[k]);
    }
  }
  return views;
}

}  // namespace

bool mesh_texture_available() { return exporting::texture_png_available(); }

core::InitResult<MeshReport> export_mesh(TileStore& store, const std::filesystem::path& obj_path, const MeshConfig& config,
                                         const ExportProgress& progress) {
  const std::vector<TileKey> keys = store.list_tiles();
  if (keys.empty()) return error(ErrorCode::not_found, store.directory(), "the map has no tiles");
  auto report_progress = [&](std::size_t thousandths) {
    if (progress) progress(std::min(thousandths, kProgressTotal), kProgressTotal);
  };
  const TileBox box = box_of(keys);
  DsmGrid grid;
  grid.first = first_cell({box.ix_min, box.iy_min});
  grid.width = static_cast<std::size_t>(box.ix_max - box.ix_min + 1) * kTileEdgeCells;
  grid.height = static_cast<std::size_t>(box.iy_max - box.iy_min + 1) * kTileEdgeCells;
  if (grid.width * grid.height > kMaxGridCells || grid.width >= exporting::kLatticeLimit || grid.height >= exporting::kLatticeLimit)
    return error(ErrorCode::capacity_exceeded, obj_path,
                 "the map's tiles span " + std::to_string(grid.width) + " x " + std::to_string(grid.height) +
                     " cells, more than the mesh export holds (2^30 cells, 4 GiB of heights)");
  grid.heights_m.assign(grid.width * grid.height, std::numeric_limits<float>::quiet_NaN());

  MeshReport report;
  report.tiles = keys.size();
  auto tile = std::make_unique<Tile>();
  for (std::size_t n = 0; n < keys.size(); ++n) {
    if (store.read(keys[n], *tile) == TileLoad::loaded) {
      load_tile(keys[n], *tile, grid);
    } else {
      ++report.tiles_damaged;  // the store reported it; its cells stay holes
    }
    report_progress((n + 1) * kLoaded / keys.size());
  }
  if (grid.observed == 0) return error(ErrorCode::not_found, obj_path, "the map has no observed DSM cell");
  report.observed_cells = grid.observed;
  report.max_height_error_m =
      config.max_height_error_m > 0.0 ? config.max_height_error_m : std::max(kMinTolerance_m, 2.0 * grid.median_sigma_m());

  // Triangulate the observed cells' bounding box.
  const exporting::HeightGridView view{grid.heights_m.data() + static_cast<std::size_t>(grid.j_lo) * grid.width + static_cast<std::size_t>(grid.i_lo),
                                       grid.width, grid.i_hi - grid.i_lo + 1, grid.j_hi - grid.j_lo + 1};
  const exporting::TerrainMesh mesh = exporting::triangulate_terrain(
      view, {report.max_height_error_m, std::max<std::size_t>(config.max_vertices, 4)},
      [&](double f) { report_progress(kLoaded + static_cast<std::size_t>(f * static_cast<double>(kTriangulated - kLoaded))); });
  report.vertices = mesh.vertices.size();
  report.triangles = mesh.triangles.size();
  report.height_error_m = mesh.max_error_m;
  report.reached_tolerance = mesh.reached_tolerance;
  report.uncovered_cells = mesh.uncovered_cells;

  const std::int64_t i_lo = grid.first.i + grid.i_lo, j_lo = grid.first.j + grid.j_lo;
  const TextureGrid texture = texture_grid(i_lo, j_lo, grid.first.i + grid.i_hi, grid.first.j + grid.j_hi, std::max(config.max_texture_px, 1));
  const bool textured = exporting::texture_png_available();

  // Vertices: the cell centres, in UTM and ellipsoidal height when the map is anchored.
  std::optional<exporting::MapProjection> projection;
  if (store.georeference()) projection.emplace(*store.georeference());
  const double res = store.geometry().resolution_m;
  exporting::ObjMesh obj;
  std::vector<Eigen::Vector3d> p_map_m;  // the vertices in the map frame, for the view texturer
  if (config.view_texturer != nullptr) p_map_m.reserve(mesh.vertices.size());
  obj.positions_m.reserve(mesh.vertices.size());
  obj.uv.reserve(mesh.vertices.size());
  std::array<double, 3> lowest{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity()};
  for (const LatticePoint& v : mesh.vertices) {
    const std::int64_t ci = i_lo + v.i, cj = j_lo + v.j;
    std::array<double, 3> p{(static_cast<double>(ci) + 0.5) * res, (static_cast<double>(cj) + 0.5) * res,
                            static_cast<double>(view.at(v.i, v.j))};
    if (config.view_texturer != nullptr) p_map_m.emplace_back(p[0], p[1], p[2]);
    if (projection) {
      const exporting::Geodetic g = projection->geodetic_from_enu(p[0], p[1], p[2]);
      projection->utm_from_geodetic(g.latitude_deg, g.longitude_deg, p[0], p[1]);
      p[2] = g.height_m;
    }
    for (std::size_t k = 0; k < 3; ++k) lowest[k] = std::min(lowest[k], p[k]);
    obj.positions_m.push_back(p);
    obj.uv.push_back({(static_cast<double>(ci - texture.i0) + 0.5) / (static_cast<double>(texture.width_px) * texture.cells),
                      (static_cast<double>(cj - texture.j0) + 0.5) / (static_cast<double>(texture.height_px) * texture.cells)});
  }
  grid.heights_m = {};  // the texture comes next: never both in memory
  if (!mesh.vertices.empty()) {
    for (std::size_t k = 0; k < 3; ++k) report.origin_m[k] = std::floor(lowest[k]);
  }
  for (auto& p : obj.positions_m) {
    for (std::size_t k = 0; k < 3; ++k) p[k] -= report.origin_m[k];
  }
  obj.triangles = mesh.triangles;
  report.epsg = projection ? projection->georeference().epsg() : 0;

  const std::string stem = obj_path.stem().string();
  const std::filesystem::path dir = obj_path.parent_path();
  const std::string mtl_name = stem + ".mtl", texture_name = stem + "_texture.png";
  obj.materials.push_back({"strata_orthophoto", textured ? texture_name : std::string()});
  std::vector<std::uint32_t> views_used;
  if (config.view_texturer != nullptr) {
    STRATA_TRY(used, texture_from_views(*config.view_texturer, p_map_m, obj));
    views_used = std::move(used);
    p_map_m = {};
    for (std::size_t n = 1; n < obj.materials.size(); ++n) obj.materials[n].texture_file = stem + "_views/" + obj.materials[n].texture_file;
    report.view_textured_triangles = static_cast<std::size_t>(
        std::count_if(obj.triangle_material.begin(), obj.triangle_material.end(), [](std::uint32_t m) { return m != 0; }));
    report.views_used = views_used.size();
  }
  const bool ortho_needed = report.view_textured_triangles < report.triangles;
  if (!ortho_needed) obj.materials.front().texture_file.clear();  // no face uses it: no texture to refer to
  std::string crs;
  if (projection) {
    const MapGeoreference& geo = projection->georeference();
    crs = "crs EPSG:" + std::to_string(geo.epsg()) + " (WGS 84 / UTM zone " + std::to_string(geo.utm_zone) + (geo.utm_north ? "N" : "S") +
          "), z: WGS84 ellipsoidal height, metres";
  } else {
    crs = "crs none: the map frame of " + store.directory().string() + " (x east, y north, z up, metres)";
  }
  const std::string origin = "origin_m " + number(report.origin_m[0]) + " " + number(report.origin_m[1]) + " " + number(report.origin_m[2]);
  obj.comments = {"strata DSM mesh: position = origin + (x, y, z)", crs, origin};
  STRATA_CHECK(exporting::write_obj(obj_path, obj, mtl_name));
  report_progress(kWritten);
  obj = {};
  if (!views_used.empty()) {
    const std::filesystem::path views_dir = dir / (stem + "_views");
    std::error_code ec;
    std::filesystem::create_directories(views_dir, ec);
    if (ec) return error(ErrorCode::io_error, views_dir, "cannot create: " + ec.message());
    for (const std::uint32_t v : views_used) {
      STRATA_CHECK(config.view_texturer->write_image(v, views_dir / config.view_texturer->image_name(v)));
    }
  }
  const std::filesystem::path origin_path = dir / (stem + ".origin.txt");
  if (!write_text(origin_path, "# strata DSM mesh " + obj_path.filename().string() + ": position = origin + (x, y, z)\n" + crs + "\n" + origin + "\n"))
    return error(ErrorCode::io_error, origin_path, "cannot write");
  if (projection && !write_text(dir / (stem + ".prj"), exporting::utm_wkt(projection->georeference()) + "\n"))
    return error(ErrorCode::io_error, dir / (stem + ".prj"), "cannot write");

  if (textured && ortho_needed) {
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(texture.width_px) * static_cast<std::size_t>(texture.height_px) * 3, kNoColour);
    for (std::size_t n = 0; n < keys.size(); ++n) {
      if (store.read(keys[n], *tile) == TileLoad::loaded) paint_tile(keys[n], *tile, texture, rgb);
      report_progress(kWritten + (n + 1) * (kProgressTotal - kWritten) / keys.size());
    }
    std::string why;
    if (!exporting::write_png_rgb(dir / texture_name, texture.width_px, texture.height_px, rgb, why))
      return error(ErrorCode::io_error, dir / texture_name, why);
    report.texture_width_px = texture.width_px;
    report.texture_height_px = texture.height_px;
    report.cells_per_texel = texture.cells;
  }
  report_progress(kProgressTotal);
  return report;
}

}  // namespace strata::mapper
