#pragma once
// A 2.5-D mesh of a DSM: a 2-D Delaunay triangulation, in the x-y plane, of a subset of the DSM's
// cell centres, grown by greedy insertion until the vertical error is below a tolerance (Garland and
// Heckbert, "Fast polygonal approximation of terrains and height fields", 1995): start from the four
// corners of the grid, and repeatedly insert the cell whose height is farthest from the triangle
// above it, restoring the Delaunay property by edge flips. Coordinates are lattice indices and the
// predicates are exact (lattice_predicates.hpp), so the co-circular points of the grid are handled.
//
// Holes stay holes. A triangle is kept only when its three vertices and every cell centre in it (edges
// included) are observed. Triangles that mix observed and unobserved cell centres are split before
// any height error is considered, at the mixing cell nearest their centroid; unobserved cells may
// become vertices of triangles that are then dropped. So the kept triangles cover every observed
// cell centre except those with no observed neighbours to form a triangle with (lone cells, lines one
// cell wide), which `uncovered_cells` counts.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "lattice_predicates.hpp"

namespace strata::mapper::exporting {

// Heights over a window of a row-major grid: height(i, j) = data[j * stride + i], NaN where never
// observed; j runs north.
struct HeightGridView {
  const float* data = nullptr;
  std::size_t stride = 0;
  std::int32_t width = 0, height = 0;
  float at(std::int32_t i, std::int32_t j) const { return data[static_cast<std::size_t>(j) * stride + static_cast<std::size_t>(i)]; }
};

struct TriangulationConfig {
  double max_error_m = 0.1;          // stop once every kept triangle is within this of its cells
  std::size_t max_vertices = 2'000'000;  // and in any case at this many vertices
};

struct TerrainMesh {
  std::vector<LatticePoint> vertices;                  // only those of kept triangles
  std::vector<std::array<std::int32_t, 3>> triangles;  // counter-clockwise seen from above
  double max_error_m = 0.0;        // the largest vertical error left at a covered observed cell
  bool reached_tolerance = true;   // false: stopped at max_vertices
  std::size_t inserted = 0;        // lattice points inserted, kept or not
  std::size_t uncovered_cells = 0; // observed cells in no kept triangle
};

// progress(fraction) now and then, rising to 1.
TerrainMesh triangulate_terrain(const HeightGridView& grid, const TriangulationConfig& config,
                                const std::function<void(double)>& progress = {});

}  // namespace strata::mapper::exporting
