#include "strata/apps/survey_view_texturer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace strata::apps {

namespace sv = estimator::survey;

namespace {

std::string file_safe(const std::string& name) {
  std::string stem = name.substr(0, name.rfind('.'));
  for (char& c : stem) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    if (!keep) c = '_';
  }
  return stem.empty() ? std::string("view") : stem;
}

}  // namespace

std::vector<std::string> survey_view_image_names(const std::vector<std::string>& frame_names) {
  std::vector<std::string> names;
  std::set<std::string> taken;
  for (std::size_t i = 0; i < frame_names.size(); ++i) {
    std::string name = file_safe(frame_names[i]);
    while (!taken.insert(name).second) name += "_" + std::to_string(i);
    names.push_back(name + ".jpg");
  }
  return names;
}

SurveyViewTexturer::SurveyViewTexturer(std::vector<sv::PlacedFrame> placed, const sv::SurveyCamera& camera, std::vector<std::string> image_names,
                                       double ground_height_m, double max_relief_m, WriteImage write_image)
    : placed_(std::move(placed)), camera_(camera), image_names_(std::move(image_names)), write_image_(std::move(write_image)) {
  half_diagonal2_px2_ = std::max(0.25 * (camera_.width_px * camera_.width_px + camera_.height_px * camera_.height_px), 1.0);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<Eigen::AlignedBox2d> boxes;
  for (std::size_t v = 0; v < placed_.size(); ++v) {
    const sv::PlacedFrame& frame = placed_[v];
    T_camera_world_.push_back(frame.T_world_camera.inverse());

    // The footprint: the image's border cut with the ground plane raised and lowered by the relief.
    // A ray at or above the horizon is taken out to 5 flying heights, enough for survey cameras.
    const Eigen::Vector3d c = frame.T_world_camera.translation();
    Eigen::AlignedBox2d box(c.head<2>());
    const double w = camera_.width_px - 1.0, h = camera_.height_px - 1.0;
    // The corners and the edge midpoints (distortion bends the edges).
    const Eigen::Vector2d border[] = {{0, 0}, {w / 2, 0}, {w, 0}, {w, h / 2}, {w, h}, {w / 2, h}, {0, h}, {0, h / 2}};
    for (const Eigen::Vector2d& px : border) {
      const Eigen::Vector3d ray = frame.T_world_camera.linear() * camera_.undistort(px).homogeneous();
      for (const double z : {ground_height_m - max_relief_m, ground_height_m + max_relief_m}) {
        const double height_m = c.z() - z;
        double s = ray.z() < -1e-9 ? height_m / -ray.z() : std::numeric_limits<double>::infinity();
        s = std::min(s, 5.0 * std::abs(height_m) / std::max(ray.norm(), 1e-9));
        if (!(s > 0.0)) continue;
        box.extend((c + s * ray).head<2>());
      }
    }
    boxes.push_back(box);
    lo = lo.cwiseMin(box.min());
    hi = hi.cwiseMax(box.max());
  }
  if (boxes.empty()) return;
  x0_m_ = lo.x();
  y0_m_ = lo.y();
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell_m)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell_m)));
  cells_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  for (std::uint32_t v = 0; v < boxes.size(); ++v) {
    const int i0 = static_cast<int>((boxes[v].min().x() - x0_m_) / kCell_m), i1 = std::min(nx_ - 1, static_cast<int>((boxes[v].max().x() - x0_m_) / kCell_m));
    const int j0 = static_cast<int>((boxes[v].min().y() - y0_m_) / kCell_m), j1 = std::min(ny_ - 1, static_cast<int>((boxes[v].max().y() - y0_m_) / kCell_m));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) cells_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)].push_back(v);
    }
  }
}

const std::vector<std::uint32_t>* SurveyViewTexturer::candidates(const Eigen::Vector2d& xy_m) const {
  const double fi = (xy_m.x() - x0_m_) / kCell_m, fj = (xy_m.y() - y0_m_) / kCell_m;
  if (!(fi >= 0.0 && fj >= 0.0 && fi < nx_ && fj < ny_)) return nullptr;
  return &cells_[static_cast<std::size_t>(fj) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(fi)];
}

bool SurveyViewTexturer::texture(const std::array<Eigen::Vector3d, 3>& p_map_m, mapper::ViewTexture& out) const {
  const std::vector<std::uint32_t>* views = candidates(((p_map_m[0] + p_map_m[1] + p_map_m[2]) / 3.0).head<2>());
  if (views == nullptr) return false;
  double best_score = 0.0;
  for (const std::uint32_t v : *views) {
    std::array<Eigen::Vector2d, 3> px;
    bool inside = true;
    for (std::size_t k = 0; k < 3 && inside; ++k) {
      inside = camera_.project(T_camera_world_[v] * p_map_m[k], px[k]) && px[k].x() >= kMargin_px && px[k].y() >= kMargin_px &&
               px[k].x() <= camera_.width_px - 1.0 - kMargin_px && px[k].y() <= camera_.height_px - 1.0 - kMargin_px;
    }
    if (!inside) continue;
    const Eigen::Vector2d a = px[1] - px[0], b = px[2] - px[0];
    // The area, discounted by up to a half towards the image's corners: over flat ground all nadir
    // views give the same area, and the one seeing the triangle nearest its centre (least oblique,
    // least vignetting and distortion) should win.
    const Eigen::Vector2d centre_px(camera_.cx_px, camera_.cy_px);
    const double r2 = ((px[0] + px[1] + px[2]) / 3.0 - centre_px).squaredNorm() / half_diagonal2_px2_;
    const double score = 0.5 * std::abs(a.x() * b.y() - a.y() * b.x()) * (1.0 - 0.5 * std::min(r2, 1.0));
    if (score <= best_score) continue;
    best_score = score;
    out.view = v;
    for (std::size_t k = 0; k < 3; ++k) {
      // Pixel centres at integer coordinates; OBJ's v runs up from the image's bottom edge.
      out.uv[k] = {(px[k].x() + 0.5) / camera_.width_px, 1.0 - (px[k].y() + 0.5) / camera_.height_px};
    }
  }
  return best_score > 0.0;
}

std::string SurveyViewTexturer::image_name(std::uint32_t view) const { return image_names_.at(placed_.at(view).input_index); }

core::InitStatus SurveyViewTexturer::write_image(std::uint32_t view, const std::filesystem::path& path) const {
  return write_image_(placed_.at(view).input_index, path);
}

}  // namespace strata::apps
