// The survey pose stage on real frames (the first 12 of Seneca, one strip and the turn): frames per
// second on one core through IncrementalReconstruction::add_frame, for SIFT (the default), ORB and
// AKAZE, at the default work width (900 px) and at the stored resolution (1800 x 1350, 2.4 MP). ORB at
// 900 px is the baseline of the ratios (same run, same machine). The 2 fps target of issue 8 reads
// off items_per_second. Run: build/lead/tests/estimator/bench_survey (needs ../shared/data/seneca).
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include <benchmark/benchmark.h>

#include "strata/estimator/geo/local_geodetic_frame.hpp"
#include "strata/estimator/survey/image_folder.hpp"
#include "strata/estimator/survey/incremental_reconstruction.hpp"

namespace sv = strata::estimator::survey;

namespace {

constexpr std::size_t kFrames = 12;

struct Loaded {
  std::vector<sv::SurveyFrame> frames;
  std::vector<sv::SurveyImage> images;
  std::optional<strata::estimator::geo::LocalGeodeticFrame> enu;  // at the first frame's fix, as strata survey
};

const Loaded& frames_at(int width_px) {
  static std::map<int, Loaded> cache;
  auto it = cache.find(width_px);
  if (it != cache.end()) return it->second;
  Loaded& l = cache[width_px];
  auto folder = sv::scan_image_folder(STRATA_SENECA "/images");
  if (!folder.ok()) return l;
  for (std::size_t i = 0; i < kFrames && i < folder.value().frames.size(); ++i) {
    auto image = sv::load_survey_image_at_width(folder.value().frames[i], width_px);
    if (!image.ok()) continue;
    l.frames.push_back(folder.value().frames[i]);
    l.images.push_back(std::move(image.value()));
  }
  if (!l.frames.empty()) {
    const auto& gps = l.frames.front().gps;
    auto enu = strata::estimator::geo::LocalGeodeticFrame::create({gps.latitude_deg, gps.longitude_deg, gps.altitude_m});
    if (enu.ok()) l.enu.emplace(std::move(enu.value()));
  }
  return l;
}

void BM_PoseStage(benchmark::State& state, strata::estimator::stereo::FeatureKind kind, int width_px) {
  const Loaded& l = frames_at(width_px);
  if (l.images.size() < kFrames || !l.enu) {
    state.SkipWithError("the Seneca frames are not readable here");
    return;
  }
  std::size_t placed = 0;
  for (auto _ : state) {
    sv::ReconstructionConfig config;
    config.features = kind;
    auto rec = std::move(sv::create_reconstruction(config).value());
    for (std::size_t i = 0; i < l.images.size(); ++i) {
      sv::FrameInput input;
      input.grey = &l.images[i].grey;
      input.camera.width_px = l.images[i].grey.width;
      input.camera.height_px = l.images[i].grey.height;
      input.camera.f_px = l.images[i].camera.focal_px;
      input.camera.cx_px = (input.camera.width_px - 1) / 2.0;
      input.camera.cy_px = (input.camera.height_px - 1) / 2.0;
      const auto& gps = l.frames[i].gps;
      const auto enu = l.enu->wgs84_to_enu({gps.latitude_deg, gps.longitude_deg, gps.altitude_m});
      input.has_gnss = enu.ok();
      if (enu.ok()) input.gnss_enu_m = enu.value();
      rec->add_frame(input);
    }
    placed = rec->placed_frames().size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * l.images.size()));
  state.counters["placed"] = static_cast<double>(placed);
  state.counters["megapixels"] = l.images[0].grey.width * l.images[0].grey.height / 1e6;
}

}  // namespace

BENCHMARK_CAPTURE(BM_PoseStage, orb_900px_baseline, strata::estimator::stereo::FeatureKind::orb, 900)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_PoseStage, sift_900px, strata::estimator::stereo::FeatureKind::sift, 900)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_PoseStage, akaze_900px, strata::estimator::stereo::FeatureKind::akaze, 900)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_PoseStage, orb_1800px, strata::estimator::stereo::FeatureKind::orb, 1800)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_PoseStage, sift_1800px, strata::estimator::stereo::FeatureKind::sift, 1800)
    ->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
