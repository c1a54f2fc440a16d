// The image front end with OpenCV's detectors (built only where OpenCV is found).
#include "strata/estimator/stereo/stereo_frontend.hpp"

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "strata/estimator/stereo/rectification.hpp"

namespace strata::estimator::stereo {

namespace {

cv::Ptr<cv::Feature2D> make_detector(FeatureKind kind, std::size_t max_features) {
  const int n = static_cast<int>(max_features);
  switch (kind) {
    case FeatureKind::sift: return cv::SIFT::create(n);
    case FeatureKind::orb: return cv::ORB::create(n);
    case FeatureKind::akaze: return cv::AKAZE::create();  // no count limit: the strongest are kept after detection
  }
  return {};
}

class OpenCvStereoFrontend final : public StereoFrontend {
 public:
  OpenCvStereoFrontend(const StereoRig& rig, const RectifiedStereo& rectified, const StereoFrontendConfig& config)
      : rig_(rig),
        rectified_(rectified),
        config_(config),
        detector_(make_detector(config.features, config.max_features)),
        matcher_(rig, rectified, config.matching, config.max_features),
        tracker_(rectified.camera, config.tracking, config.max_features) {
    const DescriptorMetric metric = detector_->descriptorType() == CV_32F ? DescriptorMetric::euclidean_float
                                                                          : DescriptorMetric::hamming_binary;
    const std::size_t size = static_cast<std::size_t>(detector_->descriptorSize());
    for (FeatureSet& f : left_) f.reserve(config.max_features, metric, size);
    right_.reserve(config.max_features, metric, size);
    for (auto& l : landmarks_) l.reserve(config.max_features);
    for (auto& k : keypoints_) k.reserve(2 * config.max_features);
  }

  StereoFrameReport process(core::Timestamp t, const GrayImageView& left, const GrayImageView& right,
                            const RigidTransform& prior) override {
    StereoFrameReport report;
    report.t = t;
    FeatureSet& left_now = left_[current_];
    detect(left, rig_.cam0, rectified_.R_rect0_cam0, 0, left_now);
    detect(right, rig_.cam1, rectified_.R_rect1_cam1, 1, right_);
    report.features_left = left_now.size();
    report.features_right = right_.size();
    std::vector<StereoLandmark>& now = landmarks_[current_];
    report.stereo = matcher_.match(left_now, right_, now);
    if (have_previous_) {
      const int before = 1 - current_;
      report.has_previous = true;
      report.motion = tracker_.track(landmarks_[before], left_[before], now, left_now, prior);
    }
    have_previous_ = true;
    last_ = current_;
    current_ = 1 - current_;
    return report;
  }

  core::InitResult<StereoFrameReport> process_files(core::Timestamp t, const std::string& left_png,
                                                    const std::string& right_png, const RigidTransform& prior) override {
    STRATA_CHECK(load(left_png, rig_.cam0, images_[0]));
    STRATA_CHECK(load(right_png, rig_.cam1, images_[1]));
    return process(t, view(images_[0]), view(images_[1]), prior);
  }

  const RectifiedStereo& rectified() const override { return rectified_; }
  const std::vector<StereoLandmark>& landmarks() const override { return landmarks_[last_]; }

 private:
  static GrayImageView view(const cv::Mat& m) {
    return GrayImageView{m.ptr<std::uint8_t>(0), m.cols, m.rows, m.step[0]};
  }

  static core::InitStatus load(const std::string& path, const PinholeRadtan& camera, cv::Mat& image) {
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) return core::InitError{core::ErrorCode::corrupt_data, "image " + path + ": missing or not a readable image"};
    if (image.cols != camera.width_px || image.rows != camera.height_px) {
      return core::InitError{core::ErrorCode::corrupt_data,
                             "image " + path + ": " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                 ", the calibration is for " + std::to_string(camera.width_px) + "x" +
                                 std::to_string(camera.height_px)};
    }
    return core::Ok{};
  }

  void detect(const GrayImageView& image, const PinholeRadtan& camera, const Mat3& R_rect_cam, int side, FeatureSet& out) {
    // cv::Mat over the caller's pixels (no copy); OpenCV's API takes a mutable pointer but only reads it.
    const cv::Mat mat(image.height_px, image.width_px, CV_8UC1, const_cast<std::uint8_t*>(image.pixels), image.stride_bytes);
    std::vector<cv::KeyPoint>& keypoints = keypoints_[side];
    cv::Mat& descriptors = descriptors_[side];
    keypoints.clear();
    if (config_.features == FeatureKind::akaze) {
      detector_->detect(mat, keypoints);
      cv::KeyPointsFilter::retainBest(keypoints, static_cast<int>(config_.max_features));
      detector_->compute(mat, keypoints, descriptors);
    } else {
      detector_->detectAndCompute(mat, cv::noArray(), keypoints, descriptors);
    }
    out.clear();
    for (std::size_t i = 0; i < keypoints.size(); ++i) {
      const Eigen::Vector2d px(static_cast<double>(keypoints[i].pt.x), static_cast<double>(keypoints[i].pt.y));
      const int row = static_cast<int>(i);
      if (out.metric() == DescriptorMetric::euclidean_float) {
        out.add_float(px, descriptors.ptr<float>(row), static_cast<std::size_t>(descriptors.cols));
      } else {
        out.add_binary(px, descriptors.ptr<std::uint8_t>(row), static_cast<std::size_t>(descriptors.cols));
      }
    }
    rectify_features(out, camera, R_rect_cam, rectified_.camera);
  }

  StereoRig rig_;
  RectifiedStereo rectified_;
  StereoFrontendConfig config_;
  cv::Ptr<cv::Feature2D> detector_;
  StereoMatcher matcher_;
  TemporalTracker tracker_;
  FeatureSet left_[2], right_;
  std::vector<StereoLandmark> landmarks_[2];
  std::vector<cv::KeyPoint> keypoints_[2];
  cv::Mat descriptors_[2], images_[2];
  int current_ = 0, last_ = 0;
  bool have_previous_ = false;
};

}  // namespace

bool stereo_frontend_available() { return true; }

core::InitResult<std::unique_ptr<StereoFrontend>> create_stereo_frontend(const StereoRig& rig,
                                                                         const StereoFrontendConfig& config) {
  if (config.max_features < 3) {
    return core::InitError{core::ErrorCode::invalid_argument, "stereo front end: max_features must be at least 3"};
  }
  STRATA_TRY(rectified, rectify_stereo(rig));
  return std::unique_ptr<StereoFrontend>(std::make_unique<OpenCvStereoFrontend>(rig, rectified, config));
}

}  // namespace strata::estimator::stereo
