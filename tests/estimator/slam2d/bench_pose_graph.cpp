// Cost of optimizing the pose graph at the size planar SLAM reaches: 10 laps of a 87.5 m square, 7001
// poses, 7000 odometry constraints and 252 loop closures, every pose starting where odometry puts it.
// BM_Resolve/OneIteration (one linearization, factorization and step on an analysed pattern) is the
// baseline; BM_Resolve/Converged a full solve on the same pattern; BM_FirstSolve adds the ordering and symbolic analysis
// that follow new poses or constraints, which is what each background optimization pays.
#include "pose_graph_scenario.hpp"

#include <benchmark/benchmark.h>

namespace strata::estimator::slam2d {
namespace {

const scenario::PoseGraphScenario& laps() {
  static const scenario::PoseGraphScenario s = [] {
    scenario::SquareLapsSpec spec;
    spec.laps = 10;
    spec.poses_per_side = 175;
    spec.loop_closure_every = 25;
    return scenario::square_laps(spec);
  }();
  return s;
}

void load_or_skip(PoseGraph2d& graph, const PoseGraphConfig& config, benchmark::State& state) {
  const scenario::PoseGraphScenario& s = laps();
  if (!graph.init(static_cast<int>(s.dead_reckoned.size()), static_cast<int>(s.constraints.size()), config).ok() ||
      !scenario::load(graph, s)) {
    state.SkipWithError("graph did not load");
  }
}

void reset_to_odometry(PoseGraph2d& graph) {
  const scenario::PoseGraphScenario& s = laps();
  for (int i = 0; i < graph.pose_count(); ++i) graph.set_pose(i, s.dead_reckoned[static_cast<std::size_t>(i)]);
}

void count(benchmark::State& state, const PoseGraphSolveReport& report) {
  state.counters["iterations"] = report.iterations;
  state.counters["converged"] = report.converged ? 1.0 : 0.0;
}

// Re-solves from odometry after the pattern was analysed: one LM iteration (the baseline) or as many as
// it takes to converge.
void BM_Resolve(benchmark::State& state, int max_iterations) {
  PoseGraphConfig config;
  config.max_iterations = max_iterations;
  PoseGraph2d graph;
  load_or_skip(graph, config, state);
  graph.optimize();  // analyses the pattern
  PoseGraphSolveReport report;
  for (auto _ : state) {
    state.PauseTiming();
    reset_to_odometry(graph);
    state.ResumeTiming();
    report = graph.optimize();
    benchmark::DoNotOptimize(report);
  }
  count(state, report);
}
BENCHMARK_CAPTURE(BM_Resolve, OneIteration, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Resolve, Converged, PoseGraphConfig{}.max_iterations)->Unit(benchmark::kMillisecond);

void BM_FirstSolve(benchmark::State& state) {
  PoseGraph2d graph;
  PoseGraphSolveReport report;
  for (auto _ : state) {
    state.PauseTiming();
    load_or_skip(graph, PoseGraphConfig{}, state);
    state.ResumeTiming();
    report = graph.optimize();
    benchmark::DoNotOptimize(report);
  }
  count(state, report);
}
BENCHMARK(BM_FirstSolve)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace strata::estimator::slam2d

BENCHMARK_MAIN();
