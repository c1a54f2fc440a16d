// Time per stereo frame of the front end on real EuRoC V1_01 pairs (752x480), per detector, against
// the camera period (20 Hz: 50 ms). `headroom` is the period over the time per frame (> 1: keeps up
// on this core). BM_StereoFrameFromPng adds the PNG decoding of both images; the others start from
// decoded images in memory. Needs ../shared/data/euroc_v101_micro.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>

#include "strata/estimator/stereo/euroc_dataset.hpp"
#include "strata/estimator/stereo/stereo_frontend.hpp"

namespace {

namespace st = strata::estimator::stereo;

constexpr std::size_t kFrames = 10;

struct Data {
  st::EurocDataset dataset;
  std::vector<cv::Mat> left, right;
  bool ok = false;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    auto read = st::read_euroc(STRATA_EUROC_V101_MICRO);
    if (!read.ok()) return out;
    out.dataset = std::move(read).value();
    for (std::size_t i = 0; i < kFrames && i < out.dataset.frames.size(); ++i) {
      out.left.push_back(cv::imread(out.dataset.frames[i].left_png, cv::IMREAD_GRAYSCALE));
      out.right.push_back(cv::imread(out.dataset.frames[i].right_png, cv::IMREAD_GRAYSCALE));
    }
    out.ok = out.left.size() == kFrames;
    return out;
  }();
  return d;
}

st::GrayImageView view(const cv::Mat& m) { return {m.ptr<std::uint8_t>(0), m.cols, m.rows, m.step[0]}; }

void set_counters(benchmark::State& state, std::size_t matches, double period_s) {
  state.counters["headroom"] = benchmark::Counter(period_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["matches"] = benchmark::Counter(static_cast<double>(matches), benchmark::Counter::kAvgIterations);
  state.counters["period_ms"] = period_s * 1000.0;
}

void BM_StereoFrame(benchmark::State& state, st::FeatureKind kind) {
  const Data& d = data();
  if (!d.ok) {
    state.SkipWithError("EuRoC V1_01 micro data not found");
    return;
  }
  st::StereoFrontendConfig config;
  config.features = kind;
  auto frontend = st::create_stereo_frontend(d.dataset.rig, config);
  if (!frontend.ok()) {
    state.SkipWithError(frontend.error().message.c_str());
    return;
  }
  std::size_t i = 0, matches = 0;
  for (auto _ : state) {
    const auto r = frontend.value()->process(d.dataset.frames[i].t, view(d.left[i]), view(d.right[i]), {});
    matches += r.stereo.matches;
    benchmark::DoNotOptimize(r.motion.T_prev_curr.t_m);
    i = (i + 1) % kFrames;
  }
  set_counters(state, matches, 1.0 / d.dataset.camera_rate_hz);
}

void BM_StereoFrameFromPng(benchmark::State& state) {
  const Data& d = data();
  if (!d.ok) {
    state.SkipWithError("EuRoC V1_01 micro data not found");
    return;
  }
  auto frontend = st::create_stereo_frontend(d.dataset.rig, st::StereoFrontendConfig{});
  if (!frontend.ok()) {
    state.SkipWithError(frontend.error().message.c_str());
    return;
  }
  std::size_t i = 0, matches = 0;
  for (auto _ : state) {
    const auto& f = d.dataset.frames[i];
    const auto r = frontend.value()->process_files(f.t, f.left_png, f.right_png, {});
    if (r.ok()) matches += r.value().stereo.matches;
    i = (i + 1) % kFrames;
  }
  set_counters(state, matches, 1.0 / d.dataset.camera_rate_hz);
}

BENCHMARK_CAPTURE(BM_StereoFrame, sift, st::FeatureKind::sift)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StereoFrame, orb, st::FeatureKind::orb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StereoFrame, akaze, st::FeatureKind::akaze)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoFrameFromPng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
