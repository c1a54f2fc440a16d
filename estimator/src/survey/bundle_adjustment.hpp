#pragma once
// Bundle adjustment of survey frames with Ceres: reprojection residuals (Huber, in pixels) of every
// observation through the shared camera (f, k1, k2 refined or held; the principal point held: a
// nadir survey hardly constrains it), and GNSS residuals on the camera centres, each axis divided by
// its standard deviation (Huber too: a multipath fix must not drag the block). Frames not marked
// variable and the camera, when not refined, are held constant: a sliding window adjusts its frames
// against the fixed ones around it, and the whole survey is adjusted once at the end.
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace strata::estimator::survey {

struct BaObservation {
  int frame = -1;
  int point = -1;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
};

struct BaGnssPrior {
  int frame = -1;
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();
  double sigma_horizontal_m = 3.0;
  double sigma_vertical_m = 5.0;
};

// Parameter blocks are the reconstruction's own storage: pose = angle-axis of R_camera_world, then
// the camera centre in the world; camera = f_px, k1, k2.
struct BaProblem {
  std::vector<std::array<double, 6>>* poses = nullptr;
  std::vector<std::array<double, 3>>* points = nullptr;
  std::array<double, 3>* camera = nullptr;
  double cx_px = 0.0, cy_px = 0.0;
  std::vector<BaObservation> observations;  // only those to use
  std::vector<BaGnssPrior> gnss;            // only of variable frames
  std::vector<bool> frame_variable;         // per frame; a frame used but not variable is held
  bool refine_camera = false;
  // When the camera is refined: its focal length is held near the nominal one by this relative
  // standard deviation (0: free). Over flat ground seen straight down, focal length and ground depth
  // trade against each other almost freely; the nominal value (EXIF) breaks the tie.
  double nominal_f_px = 0.0;
  double focal_prior_sigma = 0.0;
};

struct BaOptions {
  int max_iterations = 30;
  double huber_px = 2.0;
  double gnss_huber_sigmas = 3.0;
};

struct BaSummary {
  bool converged = false;
  int iterations = 0;
  std::size_t residual_blocks = 0;
  double initial_rms_px = 0.0;  // reprojection RMS of the used observations before and after
  double final_rms_px = 0.0;
};

BaSummary solve_bundle(BaProblem& problem, const BaOptions& options);

// The reprojection of a world point through pose and camera (the model the adjustment uses);
// false when it is behind the camera.
bool reproject(const std::array<double, 6>& pose, const std::array<double, 3>& camera, double cx_px, double cy_px,
               const Eigen::Vector3d& p_world, Eigen::Vector2d& px);

}  // namespace strata::estimator::survey
