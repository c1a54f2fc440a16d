#include "terrain_triangulation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "indexed_max_heap.hpp"
#include "strata/mapper/grid_geometry.hpp"

namespace strata::mapper::exporting {

namespace {

// A triangle that mixes observed and unobserved cell centres is split before any height error counts.
constexpr double kMustSplit = std::numeric_limits<double>::infinity();
constexpr std::size_t kProgressEvery = 1024;

std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return -floor_div(-a, b); }

// Calls row(j, i_first, i_last) for every lattice row crossing the closed counter-clockwise triangle
// (a, b, c), with the exact span of lattice points inside it (edges included).
template <typename Row>
void for_each_row(LatticePoint a, LatticePoint b, LatticePoint c, Row&& row) {
  const std::array<LatticePoint, 3> v{a, b, c};
  const std::int32_t j_min = std::min({a.j, b.j, c.j}), j_max = std::max({a.j, b.j, c.j});
  const std::int32_t i_min = std::min({a.i, b.i, c.i}), i_max = std::max({a.i, b.i, c.i});
  for (std::int32_t j = j_min; j <= j_max; ++j) {
    std::int64_t lo = i_min, hi = i_max;
    for (std::size_t k = 0; k < 3 && lo <= hi; ++k) {
      // Left of or on edge p -> q: (q - p) x (x - p) >= 0, i.e. ey * (i - p.i) <= ex * (j - p.j).
      const LatticePoint p = v[k], q = v[(k + 1) % 3];
      const std::int64_t ex = q.i - p.i, ey = q.j - p.j, rhs = ex * (j - p.j);
      if (ey > 0) {
        hi = std::min(hi, p.i + floor_div(rhs, ey));
      } else if (ey < 0) {
        lo = std::max(lo, p.i + ceil_div(rhs, ey));
      } else if (rhs < 0) {
        lo = hi + 1;
      }
    }
    if (lo <= hi) row(j, static_cast<std::int32_t>(lo), static_cast<std::int32_t>(hi));
  }
}

class Triangulator {
 public:
  Triangulator(const HeightGridView& grid, const TriangulationConfig& config) : grid_(grid), config_(config) {}

  TerrainMesh run(const std::function<void(double)>& progress) {
    TerrainMesh mesh;
    if (grid_.width < 2 || grid_.height < 2) return mesh;
    const std::int32_t w = grid_.width - 1, h = grid_.height - 1;
    const std::int32_t v0 = add_vertex({0, 0}), v1 = add_vertex({w, 0}), v2 = add_vertex({w, h}), v3 = add_vertex({0, h});
    add_triangle({v0, v1, v2}, {-1, 1, -1});
    add_triangle({v0, v2, v3}, {-1, -1, 0});
    scan(0);
    scan(1);
    double first_error = 0.0, reported = 0.0;
    mesh.reached_tolerance = true;
    while (!heap_.empty()) {
      if (points_.size() >= config_.max_vertices) {
        mesh.reached_tolerance = false;
        break;
      }
      const std::int32_t t = heap_.top();
      ++epoch_;
      touched_.clear();
      insert(t, scores_[static_cast<std::size_t>(t)].candidate);
      for (const std::int32_t u : touched_) scan(u);
      ++mesh.inserted;
      if (progress && mesh.inserted % kProgressEvery == 0 && !heap_.empty()) {
        // Error falls roughly geometrically with insertions: report the larger of the log-error and the
        // vertex-budget fractions, never going back.
        const double top = heap_.top_key();
        double fraction = static_cast<double>(points_.size()) / static_cast<double>(config_.max_vertices);
        if (std::isfinite(top)) {
          if (first_error == 0.0) first_error = top;
          if (first_error > config_.max_error_m && config_.max_error_m > 0.0 && top < first_error)
            fraction = std::max(fraction, std::log(first_error / top) / std::log(first_error / config_.max_error_m));
        }
        reported = std::max(reported, std::min(fraction, 1.0));
        progress(reported);
      }
    }
    finish(mesh);
    if (progress) progress(1.0);
    return mesh;
  }

 private:
  struct Triangle {
    std::array<std::int32_t, 3> v{};    // counter-clockwise
    std::array<std::int32_t, 3> adj{};  // adj[k]: across the edge opposite v[k]; -1 on the grid's border
  };
  struct Score {
    double priority = -1.0;   // kMustSplit, the largest height error, or -1 (nothing to insert)
    double error_m = 0.0;     // the largest height error over its cells (kept triangles)
    LatticePoint candidate;   // the cell to insert next
    bool keep = false;        // all its vertices and cells observed
  };

  LatticePoint point(std::int32_t v) const { return points_[static_cast<std::size_t>(v)]; }
  Triangle& tri(std::int32_t t) { return tris_[static_cast<std::size_t>(t)]; }
  bool observed(LatticePoint p) const { return !std::isnan(grid_.at(p.i, p.j)); }

  std::int32_t add_vertex(LatticePoint p) {
    points_.push_back(p);
    return static_cast<std::int32_t>(points_.size() - 1);
  }
  std::int32_t add_triangle(std::array<std::int32_t, 3> v, std::array<std::int32_t, 3> adj) {
    tris_.push_back({v, adj});
    scores_.emplace_back();
    stamp_.push_back(0);
    return static_cast<std::int32_t>(tris_.size() - 1);
  }
  void set_triangle(std::int32_t t, std::array<std::int32_t, 3> v, std::array<std::int32_t, 3> adj) { tri(t) = {v, adj}; }
  void replace_adjacent(std::int32_t n, std::int32_t from, std::int32_t to) {
    if (n < 0) return;
    for (std::int32_t& a : tri(n).adj) {
      if (a == from) a = to;
    }
  }
  void touch(std::int32_t t) {
    if (stamp_[static_cast<std::size_t>(t)] == epoch_) return;
    stamp_[static_cast<std::size_t>(t)] = epoch_;
    touched_.push_back(t);
  }
  static std::size_t next(std::size_t k) { return (k + 1) % 3; }
  static std::size_t prev(std::size_t k) { return (k + 2) % 3; }

  void insert(std::int32_t t, LatticePoint p) {
    const std::int32_t vp = add_vertex(p);
    const Triangle& tr = tri(t);
    int on_edge = -1;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int64_t o = orient(point(tr.v[next(k)]), point(tr.v[prev(k)]), p);
      assert(o >= 0);  // the candidate lies in its triangle's closure
      if (o == 0) on_edge = static_cast<int>(k);
    }
    if (on_edge < 0) {
      split_inside(t, vp);
    } else {
      split_edge(t, static_cast<std::size_t>(on_edge), vp);
    }
    while (!stack_.empty()) {
      const auto [u, k] = stack_.back();
      stack_.pop_back();
      legalize(u, k);
    }
  }

  void split_inside(std::int32_t t, std::int32_t p) {
    const Triangle old = tri(t);
    const std::int32_t a = old.v[0], b = old.v[1], c = old.v[2];
    const std::int32_t t1 = add_triangle({a, p, c}, {t, old.adj[1], -1});
    const std::int32_t t2 = add_triangle({a, b, p}, {t, t1, old.adj[2]});
    tri(t1).adj[2] = t2;
    set_triangle(t, {p, b, c}, {old.adj[0], t1, t2});
    replace_adjacent(old.adj[1], t, t1);
    replace_adjacent(old.adj[2], t, t2);
    for (const std::int32_t u : {t, t1, t2}) touch(u);
    stack_.push_back({t, 0});
    stack_.push_back({t1, 1});
    stack_.push_back({t2, 2});
  }

  // p on the edge (b, c) opposite a = v[k]; the triangle across it, if any, is split too.
  void split_edge(std::int32_t t, std::size_t k, std::int32_t p) {
    const Triangle old = tri(t);
    const std::int32_t a = old.v[k], b = old.v[next(k)], c = old.v[prev(k)];
    const std::int32_t n_ca = old.adj[next(k)], n_ab = old.adj[prev(k)], u = old.adj[k];
    const std::int32_t t1 = add_triangle({a, p, c}, {u, n_ca, t});
    replace_adjacent(n_ca, t, t1);
    if (u < 0) {
      set_triangle(t, {a, b, p}, {-1, t1, n_ab});
      for (const std::int32_t x : {t, t1}) touch(x);
      stack_.push_back({t, 2});
      stack_.push_back({t1, 1});
      return;
    }
    const Triangle old_u = tri(u);
    std::size_t m = 0;
    while (old_u.adj[m] != t) ++m;
    const std::int32_t d = old_u.v[m], u_bd = old_u.adj[next(m)], u_dc = old_u.adj[prev(m)];
    assert(old_u.v[next(m)] == c && old_u.v[prev(m)] == b);
    const std::int32_t u2 = add_triangle({d, p, b}, {t, u_bd, u});
    set_triangle(t, {a, b, p}, {u2, t1, n_ab});
    set_triangle(u, {d, c, p}, {t1, u2, u_dc});
    replace_adjacent(u_bd, u, u2);
    for (const std::int32_t x : {t, t1, u, u2}) touch(x);
    stack_.push_back({t, 2});
    stack_.push_back({t1, 1});
    stack_.push_back({u, 2});
    stack_.push_back({u2, 1});
  }

  // Restores the Delaunay property across the edge opposite the new point p = v[k] of t.
  void legalize(std::int32_t t, std::size_t k) {
    const Triangle tr = tri(t);
    const std::int32_t n = tr.adj[k];
    if (n < 0) return;
    const Triangle nt = tri(n);
    std::size_t m = 0;
    while (nt.adj[m] != t) ++m;
    const std::int32_t a = tr.v[k], b = tr.v[next(k)], c = tr.v[prev(k)], q = nt.v[m];
    if (incircle_sign(point(a), point(b), point(c), point(q)) <= 0) return;  // co-circular: either diagonal is Delaunay
    const std::int32_t a_ab = tr.adj[prev(k)], a_ca = tr.adj[next(k)];
    const std::int32_t n_bq = nt.adj[next(m)], n_qc = nt.adj[prev(m)];
    set_triangle(t, {a, b, q}, {n_bq, n, a_ab});
    set_triangle(n, {a, q, c}, {n_qc, a_ca, t});
    replace_adjacent(n_bq, n, t);
    replace_adjacent(a_ca, t, n);
    touch(t);
    touch(n);
    stack_.push_back({t, 0});
    stack_.push_back({n, 0});
  }

  // Scores a triangle: what to insert next in it, and how urgently.
  void scan(std::int32_t t) {
    const Triangle& tr = tri(t);
    const LatticePoint a = point(tr.v[0]), b = point(tr.v[1]), c = point(tr.v[2]);
    const bool all_observed = observed(a) && observed(b) && observed(c);
    // The plane through the three vertices: z = z_a + gx (i - a.i) + gy (j - a.j).
    double za = 0.0, gx = 0.0, gy = 0.0;
    if (all_observed) {
      za = static_cast<double>(grid_.at(a.i, a.j));
      const double dzb = static_cast<double>(grid_.at(b.i, b.j)) - za, dzc = static_cast<double>(grid_.at(c.i, c.j)) - za;
      const auto area2 = static_cast<double>(orient(a, b, c));
      gx = (dzb * (c.j - a.j) - dzc * (b.j - a.j)) / area2;
      gy = (dzc * (b.i - a.i) - dzb * (c.i - a.i)) / area2;
    }
    const std::int64_t sx = std::int64_t{a.i} + b.i + c.i, sy = std::int64_t{a.j} + b.j + c.j;
    double worst = -1.0;
    LatticePoint worst_at{};
    std::int64_t mixed_distance = std::numeric_limits<std::int64_t>::max();
    LatticePoint mixed_at{};
    const std::array<LatticePoint, 3> corners{a, b, c};
    for_each_row(a, b, c, [&](std::int32_t j, std::int32_t i_first, std::int32_t i_last) {
      const float* row = grid_.data + static_cast<std::size_t>(j) * grid_.stride;
      const double z_row = za + gy * (j - a.j) - gx * a.i;
      for (std::int32_t i = i_first; i <= i_last; ++i) {
        const float hf = row[i];
        const bool is_observed = !std::isnan(hf);
        if (is_observed == all_observed) {
          if (!all_observed) continue;  // unobserved inside a hole triangle: nothing to do
          const double err = std::fabs(static_cast<double>(hf) - (z_row + gx * i));
          if (err > worst) {
            if ((j == a.j && i == a.i) || (j == b.j && i == b.i) || (j == c.j && i == c.i)) continue;
            worst = err;
            worst_at = {i, j};
          }
          continue;
        }
        if (std::any_of(corners.begin(), corners.end(), [&](LatticePoint v) { return v.i == i && v.j == j; })) continue;
        const std::int64_t dx = 3 * std::int64_t{i} - sx, dy = 3 * std::int64_t{j} - sy;
        const std::int64_t distance = dx * dx + dy * dy;
        if (distance < mixed_distance) {
          mixed_distance = distance;
          mixed_at = {i, j};
        }
      }
    });
    Score& s = scores_[static_cast<std::size_t>(t)];
    if (mixed_distance != std::numeric_limits<std::int64_t>::max()) {
      s = {kMustSplit, 0.0, mixed_at, false};
    } else if (all_observed) {
      s = {worst, std::max(worst, 0.0), worst_at, true};
    } else {
      s = {-1.0, 0.0, {}, false};
    }
    if (s.priority > config_.max_error_m) {
      heap_.set(t, s.priority);
    } else {
      heap_.remove(t);
    }
  }

  void finish(TerrainMesh& mesh) {
    std::vector<std::int32_t> renumber(points_.size(), -1);
    std::vector<std::uint8_t> covered(static_cast<std::size_t>(grid_.width) * static_cast<std::size_t>(grid_.height), 0);
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      if (!scores_[t].keep) continue;
      mesh.max_error_m = std::max(mesh.max_error_m, scores_[t].error_m);
      std::array<std::int32_t, 3> out{};
      for (std::size_t k = 0; k < 3; ++k) {
        const auto v = static_cast<std::size_t>(tris_[t].v[k]);
        if (renumber[v] < 0) {
          renumber[v] = static_cast<std::int32_t>(mesh.vertices.size());
          mesh.vertices.push_back(points_[v]);
        }
        out[k] = renumber[v];
      }
      mesh.triangles.push_back(out);
      const Triangle& tr = tris_[t];
      for_each_row(point(tr.v[0]), point(tr.v[1]), point(tr.v[2]), [&](std::int32_t j, std::int32_t i_first, std::int32_t i_last) {
        std::fill_n(covered.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(j) * static_cast<std::size_t>(grid_.width)) + i_first,
                    i_last - i_first + 1, std::uint8_t{1});
      });
    }
    for (std::int32_t j = 0; j < grid_.height; ++j) {
      for (std::int32_t i = 0; i < grid_.width; ++i) {
        if (covered[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid_.width) + static_cast<std::size_t>(i)] == 0 &&
            observed({i, j}))
          ++mesh.uncovered_cells;
      }
    }
  }

  HeightGridView grid_;
  TriangulationConfig config_;
  std::vector<LatticePoint> points_;
  std::vector<Triangle> tris_;
  std::vector<Score> scores_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
  std::vector<std::int32_t> touched_;
  std::vector<std::pair<std::int32_t, std::size_t>> stack_;
  IndexedMaxHeap heap_;
};

}  // namespace

TerrainMesh triangulate_terrain(const HeightGridView& grid, const TriangulationConfig& config, const std::function<void(double)>& progress) {
  return Triangulator(grid, config).run(progress);
}

}  // namespace strata::mapper::exporting
