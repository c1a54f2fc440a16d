#pragma once
// The simulated vehicle's true pose (config `sim:`), from the scenario's trajectory at the simulated
// clock's time, every period: into the log as /truth/pose (geometry_msgs/msg/PoseStamped, T_world_body
// in frame "world", ENU) so that a log carries its own ground truth, and to the mapper when it maps
// at the true pose (`mapping: {pose: truth}`).
#include "strata/apps/pose_feed.hpp"
#include "strata/apps/record_stream.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/core/task.hpp"

namespace strata::apps {

class TruthTask final : public core::Task {
 public:
  static constexpr core::Duration kPeriod = core::Duration::milliseconds(10);  // 100 Hz

  explicit TruthTask(const SimScenario& scenario) : scenario_(scenario) {}
  // Start-up: the stream and channel in the recorder.
  core::InitStatus attach_recorder(Recorder& recorder);
  // Start-up: the mapper's pose queue (full: counted in drops()).
  void set_pose_output(PoseQueue& queue) { output_ = &queue; }

  std::string_view name() const override { return "truth"; }
  void step(core::Timestamp now) override;
  std::uint64_t drops() const { return drops_; }

 private:
  const SimScenario& scenario_;
  RecordStream* stream_ = nullptr;
  std::uint16_t channel_ = 0;
  PoseQueue* output_ = nullptr;
  std::uint64_t drops_ = 0;
};

}  // namespace strata::apps
