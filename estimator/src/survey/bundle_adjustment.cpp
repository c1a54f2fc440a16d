#include "bundle_adjustment.hpp"

#include <cmath>
#include <set>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Geometry>

namespace strata::estimator::survey {
namespace {

struct ReprojectionResidual {
  double u_px, v_px, cx_px, cy_px;

  template <typename T>
  bool operator()(const T* pose, const T* point, const T* camera, T* residual) const {
    const T d[3] = {point[0] - pose[3], point[1] - pose[4], point[2] - pose[5]};
    T p[3];
    ceres::AngleAxisRotatePoint(pose, d, p);
    // A point that a step carries behind the camera keeps a finite (large) residual rather than
    // failing the evaluation, which would end the solve; the Huber loss caps its pull.
    const T z = p[2] > T(1e-3) ? p[2] : T(1e-3);
    const T x = p[0] / z, y = p[1] / z;
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (camera[1] + r2 * camera[2]);
    residual[0] = camera[0] * radial * x + T(cx_px) - T(u_px);
    residual[1] = camera[0] * radial * y + T(cy_px) - T(v_px);
    return true;
  }
};

struct GnssResidual {
  Eigen::Vector3d enu_m;
  Eigen::Vector3d inverse_sigma;

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = (pose[3 + i] - T(enu_m(i))) * T(inverse_sigma(i));
    return true;
  }
};

struct FocalPrior {
  double nominal_f_px, inverse_sigma_px;

  template <typename T>
  bool operator()(const T* camera, T* residual) const {
    residual[0] = (camera[0] - T(nominal_f_px)) * T(inverse_sigma_px);
    return true;
  }
};

double rms_px(const BaProblem& problem) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const BaObservation& o : problem.observations) {
    Eigen::Vector2d px;
    const auto& p = (*problem.points)[static_cast<std::size_t>(o.point)];
    if (!reproject((*problem.poses)[static_cast<std::size_t>(o.frame)], *problem.camera, problem.cx_px, problem.cy_px,
                   Eigen::Vector3d(p[0], p[1], p[2]), px)) {
      continue;
    }
    sum += (px - o.px).squaredNorm();
    ++n;
  }
  return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}

}  // namespace

bool reproject(const std::array<double, 6>& pose, const std::array<double, 3>& camera, double cx_px, double cy_px,
               const Eigen::Vector3d& p_world, Eigen::Vector2d& px) {
  const ReprojectionResidual model{0.0, 0.0, cx_px, cy_px};
  const double point[3] = {p_world.x(), p_world.y(), p_world.z()};
  const Eigen::Vector3d d = p_world - Eigen::Vector3d(pose[3], pose[4], pose[5]);
  const Eigen::Vector3d w(pose[0], pose[1], pose[2]);
  const double angle = w.norm();
  const Eigen::Vector3d p_camera = angle < 1e-15 ? d : Eigen::Vector3d(Eigen::AngleAxisd(angle, w / angle) * d);
  if (!(p_camera.z() > 1e-3)) return false;
  double r[2];
  model(pose.data(), point, camera.data(), r);
  px = Eigen::Vector2d(r[0], r[1]);
  return true;
}

BaSummary solve_bundle(BaProblem& problem, const BaOptions& options) {
  BaSummary summary;
  summary.initial_rms_px = rms_px(problem);
  ceres::Problem ceres_problem;
  std::set<int> frames_used;
  for (const BaObservation& o : problem.observations) {
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 6, 3, 3>(
        new ReprojectionResidual{o.px.x(), o.px.y(), problem.cx_px, problem.cy_px});
    ceres_problem.AddResidualBlock(cost, new ceres::HuberLoss(options.huber_px),
                                   (*problem.poses)[static_cast<std::size_t>(o.frame)].data(),
                                   (*problem.points)[static_cast<std::size_t>(o.point)].data(), problem.camera->data());
    frames_used.insert(o.frame);
  }
  for (const BaGnssPrior& g : problem.gnss) {
    const Eigen::Vector3d inverse_sigma(1.0 / g.sigma_horizontal_m, 1.0 / g.sigma_horizontal_m, 1.0 / g.sigma_vertical_m);
    auto* cost = new ceres::AutoDiffCostFunction<GnssResidual, 3, 6>(new GnssResidual{g.enu_m, inverse_sigma});
    ceres_problem.AddResidualBlock(cost, new ceres::HuberLoss(options.gnss_huber_sigmas),
                                   (*problem.poses)[static_cast<std::size_t>(g.frame)].data());
    frames_used.insert(g.frame);
  }
  summary.residual_blocks = static_cast<std::size_t>(ceres_problem.NumResidualBlocks());
  if (summary.residual_blocks == 0) return summary;
  for (const int f : frames_used) {
    const bool variable = static_cast<std::size_t>(f) < problem.frame_variable.size() &&
                          problem.frame_variable[static_cast<std::size_t>(f)];
    if (!variable) ceres_problem.SetParameterBlockConstant((*problem.poses)[static_cast<std::size_t>(f)].data());
  }
  if (!problem.observations.empty() && !problem.refine_camera) ceres_problem.SetParameterBlockConstant(problem.camera->data());
  if (!problem.observations.empty() && problem.refine_camera && problem.focal_prior_sigma > 0.0 && problem.nominal_f_px > 0.0) {
    auto* cost = new ceres::AutoDiffCostFunction<FocalPrior, 1, 3>(
        new FocalPrior{problem.nominal_f_px, 1.0 / (problem.focal_prior_sigma * problem.nominal_f_px)});
    ceres_problem.AddResidualBlock(cost, nullptr, problem.camera->data());
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;  // one core per task (the survey's stages each own one)
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary result;
  ceres::Solve(solver, &ceres_problem, &result);
  summary.converged = result.termination_type == ceres::CONVERGENCE;
  summary.iterations = static_cast<int>(result.iterations.size());
  summary.final_rms_px = rms_px(problem);
  return summary;
}

}  // namespace strata::estimator::survey
