#pragma once
// The DSM as a textured 2.5-D mesh (`strata export`, layer `mesh`): Wavefront OBJ + MTL + a PNG of the
// orthophoto, for MeshLab, Blender, CloudCompare.
//  - The mesh is a 2-D Delaunay triangulation, in the x-y plane, of a subset of the observed cell
//    centres, refined by greedy insertion of the cell with the largest vertical error until every
//    observed cell is within max_height_error_m of the surface (or max_vertices is reached). Holes stay
//    holes: no triangle covers an unobserved cell centre (terrain_triangulation.hpp has the rule).
//  - Vertices are relative to an origin given in `<stem>.origin.txt` (and in the OBJ's comments): with a
//    geodetic anchor, UTM easting/northing in the anchor's zone and WGS84 ellipsoidal height (each vertex
//    converted exactly, as the LAS export does), the CRS also in `<stem>.prj` (OGC WKT); without one,
//    the map frame. Faces are counter-clockwise seen from above.
//  - The texture `<stem>_texture.png` is the orthophoto over the mesh's extent, one pixel per cell (or
//    per 2^k x 2^k cells, the mean of the coloured ones, to stay within max_texture_px), grey where no
//    view coloured the map (zlib level 4); a vertex at cell (i, j) has u = (i + 0.5 - i0) / W, v = (j + 0.5 - j0) / H
//    over the texture's extent [i0, i0 + W) x [j0, j0 + H) in cells. A build without GDAL writes the
//    mesh untextured and says so in the report.
//  - With a view texturer (the survey), each triangle a source view shows is textured from that view's
//    image instead: one material per view, its image in <stem>_views/, three uv entries per such
//    triangle; the orthophoto texture is then written only if some triangle is left to it.
// Memory: the DSM heights of the stored tiles' bounding box (4 bytes a cell: 178 MB for 1 km^2 at
// 15 cm), one tile buffer, the triangulation (about 200 bytes a vertex) and one byte a cell to count
// the covered cells, then, once the heights are freed, the texture (3 bytes a pixel). Measured: 380 MB
// peak for 1.07 km^2 at 15 cm.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "strata/core/status.hpp"
#include "strata/mapper/map_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::mapper {

// Per-triangle texture from the source views instead of the orthophoto (the survey's mesh, paper 000
// §III.D: each face textured with the part of a real image it was seen in). The mesh export asks it
// for every triangle, then has it write the images it chose.
struct ViewTexture {
  std::uint32_t view = 0;                  // the texturer's own numbering
  std::array<std::array<double, 2>, 3> uv{};  // the corners in that image, OBJ convention (0..1, v up)
};

class MeshViewTexturer {
 public:
  virtual ~MeshViewTexturer() = default;
  // The view that shows the triangle (corners in the map frame, metres) best; false when no view shows
  // all of it, and the triangle keeps the orthophoto's texture.
  virtual bool texture(const std::array<Eigen::Vector3d, 3>& p_map_m, ViewTexture& out) const = 0;
  // A file name for the view's image (no directory), unique among the views.
  virtual std::string image_name(std::uint32_t view) const = 0;
  // Writes the view's image to `path`; an error names the view's source.
  virtual core::InitStatus write_image(std::uint32_t view, const std::filesystem::path& path) const = 0;
};

struct MeshConfig {
  double max_height_error_m = 0.0;  // <= 0: twice the median standard deviation of the DSM cells, at least 1 cm
  std::size_t max_vertices = 2'000'000;
  int max_texture_px = 8192;        // the texture's larger side at most this (GPUs commonly take 8192 or 16384)
  // Null: the orthophoto textures every triangle. Otherwise the views' images go to <stem>_views/,
  // one material each, and the orthophoto texture is written only for triangles no view shows.
  const MeshViewTexturer* view_texturer = nullptr;
};

struct MeshReport {
  std::size_t tiles = 0;
  std::size_t tiles_damaged = 0;  // reported by the store and left as holes
  std::size_t observed_cells = 0;
  std::size_t vertices = 0, triangles = 0;
  double max_height_error_m = 0.0;  // the tolerance used
  double height_error_m = 0.0;      // the largest vertical error left at a covered cell
  bool reached_tolerance = true;    // false: stopped at max_vertices
  std::size_t uncovered_cells = 0;  // observed cells no triangle covers (lone cells, one-cell lines)
  int texture_width_px = 0, texture_height_px = 0;  // 0: untextured (no GDAL)
  int cells_per_texel = 1;
  std::size_t view_textured_triangles = 0;  // with view_texturer: textured from a source view
  std::size_t views_used = 0;               // and the images written for them
  int epsg = 0;                     // 0: map frame
  std::array<double, 3> origin_m{};
};

// False in a build without GDAL: the mesh is then written without texture.
bool mesh_texture_available();

// Writes obj_path and, beside it, <stem>.mtl, <stem>_texture.png, <stem>.origin.txt and (anchored) <stem>.prj.
core::InitResult<MeshReport> export_mesh(TileStore& store, const std::filesystem::path& obj_path, const MeshConfig& config = {},
                                         const ExportProgress& progress = {});

}  // namespace strata::mapper
