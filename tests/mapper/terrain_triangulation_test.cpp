// The greedy-insertion Delaunay triangulation of a DSM grid (mapper/src/export/terrain_triangulation),
// checked by brute force: every triangle counter-clockwise and non-degenerate, each interior edge shared
// by exactly two triangles, no vertex inside another triangle's circumcircle, the height error at every
// covered cell within the tolerance, and no triangle over a hole.
#include "terrain_triangulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace strata::mapper::exporting {
namespace {

constexpr float kHole = std::numeric_limits<float>::quiet_NaN();

struct Grid {
  std::int32_t width = 0, height = 0;
  std::vector<float> h;
  Grid(std::int32_t w, std::int32_t ht) : width(w), height(ht), h(static_cast<std::size_t>(w * ht), 0.0f) {}
  float& at(std::int32_t i, std::int32_t j) { return h[static_cast<std::size_t>(j * width + i)]; }
  float at(std::int32_t i, std::int32_t j) const { return h[static_cast<std::size_t>(j * width + i)]; }
  HeightGridView view() const { return {h.data(), static_cast<std::size_t>(width), width, height}; }
};

// Twice the signed area, in doubles (exact for these small lattices).
double cross(const LatticePoint& a, const LatticePoint& b, const LatticePoint& c) {
  return static_cast<double>(b.i - a.i) * (c.j - a.j) - static_cast<double>(b.j - a.j) * (c.i - a.i);
}

// Strictly inside the circumcircle of counter-clockwise a, b, c (the textbook 3x3 determinant in doubles).
bool in_circumcircle(const LatticePoint& a, const LatticePoint& b, const LatticePoint& c, const LatticePoint& d) {
  const double ax = a.i - d.i, ay = a.j - d.j, bx = b.i - d.i, by = b.j - d.j, cx = c.i - d.i, cy = c.j - d.j;
  const double det = (ax * ax + ay * ay) * (bx * cy - cx * by) - (bx * bx + by * by) * (ax * cy - cx * ay) + (cx * cx + cy * cy) * (ax * by - bx * ay);
  return det > 0.5;  // integer-valued
}

struct Checked {
  std::size_t covered = 0, interior_edges = 0, border_edges = 0;
  double max_error = 0.0;
  bool over_hole = false;
};

// Every structural property, and the height error of every lattice point in every triangle.
Checked check_mesh(const Grid& g, const TerrainMesh& mesh) {
  Checked out;
  std::map<std::pair<std::int32_t, std::int32_t>, int> directed;
  std::vector<int> cover(g.h.size(), 0);
  for (const auto& t : mesh.triangles) {
    const LatticePoint a = mesh.vertices[static_cast<std::size_t>(t[0])], b = mesh.vertices[static_cast<std::size_t>(t[1])],
                       c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const double area2 = cross(a, b, c);
    EXPECT_GT(area2, 0.0) << "clockwise or degenerate triangle";
    for (int k = 0; k < 3; ++k) {
      const auto e = std::make_pair(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]);
      EXPECT_EQ(++directed[e], 1) << "an edge used twice in one direction";
    }
    for (const LatticePoint& v : mesh.vertices) {
      EXPECT_FALSE(in_circumcircle(a, b, c, v)) << "vertex (" << v.i << ", " << v.j << ") inside a circumcircle";
    }
    const double za = static_cast<double>(g.at(a.i, a.j)), zb = static_cast<double>(g.at(b.i, b.j)), zc = static_cast<double>(g.at(c.i, c.j));
    for (std::int32_t j = std::min({a.j, b.j, c.j}); j <= std::max({a.j, b.j, c.j}); ++j) {
      for (std::int32_t i = std::min({a.i, b.i, c.i}); i <= std::max({a.i, b.i, c.i}); ++i) {
        const LatticePoint p{i, j};
        const double wa = cross(b, c, p), wb = cross(c, a, p), wc = cross(a, b, p);
        if (wa < 0 || wb < 0 || wc < 0) continue;
        ++cover[static_cast<std::size_t>(j * g.width + i)];
        if (std::isnan(g.at(i, j))) {
          out.over_hole = true;
          continue;
        }
        out.max_error = std::max(out.max_error, std::fabs(static_cast<double>(g.at(i, j)) - (wa * za + wb * zb + wc * zc) / area2));
      }
    }
  }
  for (const auto& [e, n] : directed) {
    if (directed.count({e.second, e.first}) != 0) {
      ++out.interior_edges;
    } else {
      ++out.border_edges;
    }
  }
  out.interior_edges /= 2;
  for (std::size_t k = 0; k < cover.size(); ++k) {
    if (cover[k] > 0 && !std::isnan(g.h[k])) ++out.covered;
  }
  return out;
}

std::uint64_t next(std::uint64_t& s) {
  s = s * 6364136223846793005ull + 1442695040888963407ull;
  return s >> 33;
}

TEST(TerrainTriangulation, EveryPointOfACoCircularGridGivesTwoTrianglesPerCell) {
  // All points inserted (tolerance 0, rough heights): the lattice's unit squares are co-circular, the
  // case where an inexact in-circle test flips forever or leaves slivers.
  Grid g(9, 9);
  std::uint64_t seed = 7;
  for (float& h : g.h) h = static_cast<float>(next(seed) % 1000) * 0.01f;
  const TerrainMesh mesh = triangulate_terrain(g.view(), {0.0, 1000});
  EXPECT_EQ(mesh.vertices.size(), 81u);
  ASSERT_EQ(mesh.triangles.size(), 2u * 8u * 8u);
  for (const auto& t : mesh.triangles) {
    EXPECT_EQ(cross(mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                    mesh.vertices[static_cast<std::size_t>(t[2])]),
              1.0);
  }
  const Checked c = check_mesh(g, mesh);
  EXPECT_EQ(c.interior_edges, 176u);  // E = V + F - 1 = 208, of which 32 on the border
  EXPECT_EQ(c.border_edges, 32u);
  // Euler for a disc: V - E + F = 1.
  EXPECT_EQ(81 - static_cast<int>(c.interior_edges + c.border_edges) + 128, 1);
  EXPECT_EQ(c.covered, 81u);
  EXPECT_LT(c.max_error, 1e-6);
  EXPECT_TRUE(mesh.reached_tolerance);
}

TEST(TerrainTriangulation, APlaneNeedsTwoTriangles) {
  Grid g(300, 200);
  for (std::int32_t j = 0; j < g.height; ++j)
    for (std::int32_t i = 0; i < g.width; ++i) g.at(i, j) = static_cast<float>(5.0 + 0.02 * i - 0.01 * j);
  const TerrainMesh mesh = triangulate_terrain(g.view(), {0.01, 1000});
  EXPECT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.uncovered_cells, 0u);
  EXPECT_EQ(check_mesh(g, mesh).covered, g.h.size());
}

// A Gaussian hill on a slope, with a rectangular hole and a lone observed cell inside a second hole.
Grid hill_with_holes() {
  Grid g(120, 90);
  for (std::int32_t j = 0; j < g.height; ++j) {
    for (std::int32_t i = 0; i < g.width; ++i) {
      const double r2 = (i - 70.0) * (i - 70.0) + (j - 40.0) * (j - 40.0);
      g.at(i, j) = static_cast<float>(2.0 + 0.01 * i + 6.0 * std::exp(-r2 / (2.0 * 12.0 * 12.0)));
      if (i >= 20 && i < 35 && j >= 50 && j < 61) g.at(i, j) = kHole;
      if (i >= 90 && i < 99 && j >= 70 && j < 79 && !(i == 94 && j == 74)) g.at(i, j) = kHole;
    }
  }
  return g;
}

TEST(TerrainTriangulation, AHillIsWithinTheToleranceEverywhereAndHolesStayHoles) {
  const Grid g = hill_with_holes();
  std::size_t observed = 0;
  for (const float h : g.h) observed += std::isnan(h) ? 0 : 1;
  constexpr double kTolerance = 0.05;
  const TerrainMesh mesh = triangulate_terrain(g.view(), {kTolerance, 100000});
  EXPECT_TRUE(mesh.reached_tolerance);
  const Checked c = check_mesh(g, mesh);
  EXPECT_FALSE(c.over_hole);
  EXPECT_LE(c.max_error, kTolerance);
  EXPECT_LE(mesh.max_error_m, kTolerance);
  EXPECT_NEAR(c.max_error, mesh.max_error_m, 1e-9);
  EXPECT_EQ(mesh.uncovered_cells, 1u);  // the lone cell
  EXPECT_EQ(c.covered, observed - 1);
  EXPECT_LT(mesh.triangles.size(), g.h.size() / 5) << "simplified";
}

TEST(TerrainTriangulation, RandomHolesAndRoughTerrainGiveValidMeshes) {
  // Many shapes of hole (some touching the border, some one cell wide) and rough heights exercise the
  // edge splits and flips; every mesh must pass every check.
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::uint64_t s = seed;
    Grid g(40 + static_cast<std::int32_t>(next(s) % 30), 30 + static_cast<std::int32_t>(next(s) % 30));
    for (std::int32_t j = 0; j < g.height; ++j)
      for (std::int32_t i = 0; i < g.width; ++i) g.at(i, j) = static_cast<float>(std::sin(i * 0.3) * std::cos(j * 0.2) * 2.0 + (next(s) % 100) * 0.002);
    for (int hole = 0; hole < 4; ++hole) {
      const auto i0 = static_cast<std::int32_t>(next(s) % static_cast<std::uint64_t>(g.width)), j0 = static_cast<std::int32_t>(next(s) % static_cast<std::uint64_t>(g.height));
      const auto w = 1 + static_cast<std::int32_t>(next(s) % 9), h = 1 + static_cast<std::int32_t>(next(s) % 9);
      for (std::int32_t j = j0; j < std::min(g.height, j0 + h); ++j)
        for (std::int32_t i = i0; i < std::min(g.width, i0 + w); ++i) g.at(i, j) = kHole;
    }
    std::size_t observed = 0;
    for (const float h : g.h) observed += std::isnan(h) ? 0 : 1;
    const double tolerance = 0.02 * static_cast<double>(1 + seed % 4);
    const TerrainMesh mesh = triangulate_terrain(g.view(), {tolerance, 100000});
    const Checked c = check_mesh(g, mesh);
    EXPECT_FALSE(c.over_hole) << "seed " << seed;
    EXPECT_LE(c.max_error, tolerance) << "seed " << seed;
    EXPECT_EQ(c.covered + mesh.uncovered_cells, observed) << "seed " << seed;
    EXPECT_TRUE(mesh.reached_tolerance);
  }
}

TEST(TerrainTriangulation, StopsAtTheVertexBudget) {
  const Grid g = hill_with_holes();
  const TerrainMesh mesh = triangulate_terrain(g.view(), {0.0001, 60});
  EXPECT_FALSE(mesh.reached_tolerance);
  EXPECT_LE(mesh.inserted + 4, 60u);
  EXPECT_FALSE(check_mesh(g, mesh).over_hole);  // mixed triangles are dropped, not kept
}

TEST(TerrainTriangulation, AGridWithoutAreaHasNoTriangles) {
  Grid g(1, 50);
  EXPECT_TRUE(triangulate_terrain(g.view(), {0.01, 100}).triangles.empty());
}

}  // namespace
}  // namespace strata::mapper::exporting
