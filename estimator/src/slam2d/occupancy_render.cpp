#include "strata/estimator/slam2d/occupancy_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace strata::estimator::slam2d {

bool render_occupancy(const LidarSlam2d& slam, double resolution_m, double margin_m, OccupancyImage& out) {
  out = OccupancyImage{};
  if (slam.node_count() == 0 || !(resolution_m > 0.0)) return false;
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  std::size_t most_points = 0;
  for (int n = 0; n < slam.node_count(); ++n) {
    const Pose2d T = slam.node_pose(n);
    const auto points = slam.node_points(n);
    most_points = std::max(most_points, points.size());
    for (const Eigen::Vector2f& p : points) {
      const Eigen::Vector2d q = T * p.cast<double>();
      min_x = std::min(min_x, q.x());
      max_x = std::max(max_x, q.x());
      min_y = std::min(min_y, q.y());
      max_y = std::max(max_y, q.y());
    }
    min_x = std::min(min_x, T.x_m);
    max_x = std::max(max_x, T.x_m);
    min_y = std::min(min_y, T.y_m);
    max_y = std::max(max_y, T.y_m);
  }
  out.limits.resolution_m = resolution_m;
  out.limits.min_x_m = min_x - margin_m;
  out.limits.min_y_m = min_y - margin_m;
  out.limits.width = static_cast<int>(std::ceil((max_x - min_x + 2.0 * margin_m) / resolution_m)) + 1;
  out.limits.height = static_cast<int>(std::ceil((max_y - min_y + 2.0 * margin_m) / resolution_m)) + 1;
  out.cells.assign(out.limits.cell_count(), kUnknownCell);
  out.grid.attach(out.cells, out.limits);

  const Slam2dConfig& config = slam.config();
  const OddsUpdateTable hit(config.submaps.hit_probability);
  const OddsUpdateTable miss(config.submaps.miss_probability);
  std::vector<std::uint32_t> touched;
  const double longest_ray_cells = std::hypot(out.limits.width, out.limits.height) + 4.0;
  touched.reserve(most_points * static_cast<std::size_t>(longest_ray_cells));
  std::vector<Eigen::Vector2f> world;
  world.reserve(most_points);
  for (int n = 0; n < slam.node_count(); ++n) {
    const Pose2d T = slam.node_pose(n);
    world.clear();
    for (const Eigen::Vector2f& p : slam.node_points(n)) world.push_back((T * p.cast<double>()).cast<float>());
    out.grid.insert(world, (T * config.T_base_laser).translation(), hit, miss, touched);
  }
  return true;
}

std::vector<std::uint8_t> encode_pgm(const OccupancyImage& image) {
  const GridLimits& g = image.limits;
  const std::string header = "P5\n" + std::to_string(g.width) + " " + std::to_string(g.height) + "\n255\n";
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  bytes.reserve(header.size() + g.cell_count());
  for (int row = 0; row < g.height; ++row) {
    const int y = g.height - 1 - row;  // the image's first row is the grid's top (largest y)
    for (int x = 0; x < g.width; ++x) {
      const std::uint16_t c = image.grid.cell(x, y);
      std::uint8_t v = 205;
      if (c != kUnknownCell) {
        const float p = cell_to_probability(c);
        if (p >= 0.65F) v = 0;
        else if (p <= 0.35F) v = 254;
      }
      bytes.push_back(v);
    }
  }
  return bytes;
}

}  // namespace strata::estimator::slam2d
