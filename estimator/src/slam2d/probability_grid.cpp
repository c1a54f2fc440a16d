#include "strata/estimator/slam2d/probability_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace strata::estimator::slam2d {

namespace {

constexpr int kMaxCell = 32767;

float odds(float p) { return p / (1.0F - p); }
float probability_from_odds(float o) { return o / (1.0F + o); }

}  // namespace

std::uint16_t probability_to_cell(float probability) {
  const float p = std::clamp(probability, kMinProbability, kMaxProbability);
  const float scaled = (p - kMinProbability) / (kMaxProbability - kMinProbability);
  return static_cast<std::uint16_t>(1 + std::lround(scaled * static_cast<float>(kMaxCell - 1)));
}

float cell_to_probability(std::uint16_t cell) {
  const int code = cell & (kUpdateMarker - 1);
  if (code == kUnknownCell) return 0.0F;
  return kMinProbability + (kMaxProbability - kMinProbability) * static_cast<float>(code - 1) /
                               static_cast<float>(kMaxCell - 1);
}

OddsUpdateTable::OddsUpdateTable(float update_probability) : table_(kMaxCell + 1) {
  const float update_odds = odds(update_probability);
  table_[kUnknownCell] = static_cast<std::uint16_t>(probability_to_cell(update_probability) | kUpdateMarker);
  for (int code = 1; code <= kMaxCell; ++code) {
    const float p = cell_to_probability(static_cast<std::uint16_t>(code));
    table_[static_cast<std::size_t>(code)] =
        static_cast<std::uint16_t>(probability_to_cell(probability_from_odds(odds(p) * update_odds)) | kUpdateMarker);
  }
}

void ProbabilityGrid::attach(std::span<std::uint16_t> storage, const GridLimits& limits) {
  limits_ = limits;
  cells_ = storage.data();
  std::fill_n(cells_, limits.cell_count(), kUnknownCell);
  known_ = CellBox{};
}

Eigen::Vector2i ProbabilityGrid::cell_of(const Eigen::Vector2d& point_m) const {
  return {static_cast<int>(std::floor((point_m.x() - limits_.min_x_m) / limits_.resolution_m)),
          static_cast<int>(std::floor((point_m.y() - limits_.min_y_m) / limits_.resolution_m))};
}

Eigen::Vector2d ProbabilityGrid::cell_centre(int ix, int iy) const {
  return {limits_.min_x_m + (ix + 0.5) * limits_.resolution_m, limits_.min_y_m + (iy + 0.5) * limits_.resolution_m};
}

void ProbabilityGrid::grow_known(int ix, int iy) {
  if (known_.empty()) {
    known_ = CellBox{ix, iy, ix, iy};
    return;
  }
  known_.min_x = std::min(known_.min_x, ix);
  known_.min_y = std::min(known_.min_y, iy);
  known_.max_x = std::max(known_.max_x, ix);
  known_.max_y = std::max(known_.max_y, iy);
}

void ProbabilityGrid::update(std::size_t i, const OddsUpdateTable& table, std::vector<std::uint32_t>& touched,
                             std::size_t& skipped) {
  const std::uint16_t c = cells_[i];
  if ((c & kUpdateMarker) != 0) return;  // already updated by this scan
  if (touched.size() == touched.capacity()) {  // no room to remember the marker: leave the cell alone
    ++skipped;
    return;
  }
  cells_[i] = table.apply(c);
  touched.push_back(static_cast<std::uint32_t>(i));
}

std::size_t ProbabilityGrid::insert(std::span<const Eigen::Vector2f> hits_m, const Eigen::Vector2d& origin_m,
                                    const OddsUpdateTable& hit, const OddsUpdateTable& miss,
                                    std::vector<std::uint32_t>& touched) {
  touched.clear();
  std::size_t skipped = 0;
  const double res = limits_.resolution_m;
  // Continuous cell coordinates of the origin.
  const double ox = (origin_m.x() - limits_.min_x_m) / res;
  const double oy = (origin_m.y() - limits_.min_y_m) / res;
  const int origin_x = static_cast<int>(std::floor(ox));
  const int origin_y = static_cast<int>(std::floor(oy));
  if (!contains(origin_x, origin_y)) return hits_m.size();

  // Hits first, so that a later ray through a hit cell of this scan leaves it alone.
  for (const Eigen::Vector2f& p : hits_m) {
    const Eigen::Vector2i c = cell_of(p.cast<double>());
    if (!contains(c.x(), c.y())) {
      ++skipped;
      continue;
    }
    update(index(c.x(), c.y()), hit, touched, skipped);
    grow_known(c.x(), c.y());
  }
  grow_known(origin_x, origin_y);

  // Misses: every cell the segment origin -> hit crosses before the hit cell (Amanatides & Woo).
  for (const Eigen::Vector2f& p : hits_m) {
    const double ex = (static_cast<double>(p.x()) - limits_.min_x_m) / res;
    const double ey = (static_cast<double>(p.y()) - limits_.min_y_m) / res;
    const int end_x = static_cast<int>(std::floor(ex));
    const int end_y = static_cast<int>(std::floor(ey));
    if (!contains(end_x, end_y)) continue;  // the whole ray stays inside: both ends are inside
    const double dx = ex - ox;
    const double dy = ey - oy;
    const int step_x = dx > 0 ? 1 : -1;
    const int step_y = dy > 0 ? 1 : -1;
    const double inf = 1e300;
    const double t_delta_x = dx != 0 ? std::abs(1.0 / dx) : inf;
    const double t_delta_y = dy != 0 ? std::abs(1.0 / dy) : inf;
    double t_max_x = dx > 0 ? (origin_x + 1 - ox) * t_delta_x : dx < 0 ? (ox - origin_x) * t_delta_x : inf;
    double t_max_y = dy > 0 ? (origin_y + 1 - oy) * t_delta_y : dy < 0 ? (oy - origin_y) * t_delta_y : inf;
    int x = origin_x;
    int y = origin_y;
    const int steps = std::abs(end_x - origin_x) + std::abs(end_y - origin_y);
    for (int s = 0; s < steps; ++s) {
      update(index(x, y), miss, touched, skipped);
      if (t_max_x < t_max_y) {
        t_max_x += t_delta_x;
        x += step_x;
      } else {
        t_max_y += t_delta_y;
        y += step_y;
      }
    }
  }
  for (const std::uint32_t i : touched) cells_[i] = static_cast<std::uint16_t>(cells_[i] & ~kUpdateMarker);
  return skipped;
}

bool ProbabilityGrid::crop_into(std::span<std::uint16_t> storage, ProbabilityGrid& out) const {
  GridLimits cropped = limits_;
  if (known_.empty()) {
    cropped.width = cropped.height = 0;
  } else {
    cropped.width = known_.max_x - known_.min_x + 1;
    cropped.height = known_.max_y - known_.min_y + 1;
    cropped.min_x_m = limits_.min_x_m + known_.min_x * limits_.resolution_m;
    cropped.min_y_m = limits_.min_y_m + known_.min_y * limits_.resolution_m;
  }
  if (storage.size() < cropped.cell_count()) return false;
  out.limits_ = cropped;
  out.cells_ = storage.data();
  for (int y = 0; y < cropped.height; ++y) {
    std::memcpy(out.cells_ + static_cast<std::size_t>(y) * static_cast<std::size_t>(cropped.width),
                cells_ + index(known_.min_x, known_.min_y + y), static_cast<std::size_t>(cropped.width) * 2U);
  }
  out.known_ = known_.empty() ? CellBox{} : CellBox{0, 0, cropped.width - 1, cropped.height - 1};
  return true;
}

}  // namespace strata::estimator::slam2d
