#pragma once
// The survey mesh's per-triangle texture (paper 000 §III.D, `mesh.obj` of `strata survey`): each
// triangle of the DSM mesh is textured from the placed frame that shows it largest (its projected
// area in pixels, which favours the nearest and least oblique view), discounted by up to a half the
// farther it falls from the image centre, provided all three corners fall inside that frame's image.
// Neighbouring triangles mostly share their best frame, so the mesh comes out as patches of whole
// frames, seams where the best frame changes.
// Faces are not tested for occlusion: over a 2.5-D surface seen from above, the largest projection is
// nearly always an unobstructed one; a wall seen obliquely may take its colour from its roof's view.
// Offline (after the flight): allocates freely.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "strata/core/status.hpp"
#include "strata/estimator/survey/incremental_reconstruction.hpp"
#include "strata/mapper/export/mesh_export.hpp"

namespace strata::apps {

// The file name of each frame's texture image, by input index: its file name with a .jpg extension,
// anything but letters, digits, '-' and '_' replaced by '_' (OBJ and MTL names end at white space),
// and the input index added where two frames would clash.
std::vector<std::string> survey_view_image_names(const std::vector<std::string>& frame_names);

class SurveyViewTexturer final : public mapper::MeshViewTexturer {
 public:
  // Writes the frame `input_index`'s image, at the camera's size, to the path.
  using WriteImage = std::function<core::InitStatus(std::size_t input_index, const std::filesystem::path& path)>;

  // image_names[input_index]: survey_view_image_names' for the frames. ground_height_m: a typical height of the ground in the
  // map frame, to find each frame's footprint for the candidate search (the footprints are widened
  // by max_relief_m either way).
  SurveyViewTexturer(std::vector<estimator::survey::PlacedFrame> placed, const estimator::survey::SurveyCamera& camera,
                     std::vector<std::string> image_names, double ground_height_m, double max_relief_m, WriteImage write_image);

  bool texture(const std::array<Eigen::Vector3d, 3>& p_map_m, mapper::ViewTexture& out) const override;
  std::string image_name(std::uint32_t view) const override;
  core::InitStatus write_image(std::uint32_t view, const std::filesystem::path& path) const override;

 private:
  static constexpr double kCell_m = 10.0;  // the candidate index's cell
  static constexpr double kMargin_px = 1.0;

  // The views that may show the point (null outside every footprint).
  const std::vector<std::uint32_t>* candidates(const Eigen::Vector2d& xy_m) const;

  std::vector<estimator::survey::PlacedFrame> placed_;
  double half_diagonal2_px2_ = 1.0;  // the image's half diagonal, squared
  std::vector<Eigen::Isometry3d> T_camera_world_;
  estimator::survey::SurveyCamera camera_;
  std::vector<std::string> image_names_;  // per input index
  WriteImage write_image_;
  // Views whose widened footprint box overlaps each cell of [x0, x0 + nx * kCell_m) x [y0, ...).
  double x0_m_ = 0.0, y0_m_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace strata::apps
