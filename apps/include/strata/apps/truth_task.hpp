#pragma once
// Records the simulated vehicle's true pose (config `sim:` with `record:`): /truth/pose as
// geometry_msgs/msg/PoseStamped, T_world_body at each period in frame "world" (ENU), from the
// scenario's trajectory at the simulated clock's time, so that a log carries its own ground truth.
#include "strata/apps/record_stream.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/core/task.hpp"

namespace strata::apps {

class TruthTask final : public core::Task {
 public:
  static constexpr core::Duration kPeriod = core::Duration::milliseconds(10);  // 100 Hz

  TruthTask(const SimScenario& scenario, RecordStream& stream, std::uint16_t channel)
      : scenario_(scenario), stream_(stream), channel_(channel) {}
  // Start-up: the stream and channel in the recorder.
  static core::InitResult<std::unique_ptr<TruthTask>> attach(const SimScenario& scenario, Recorder& recorder);

  std::string_view name() const override { return "truth"; }
  void step(core::Timestamp now) override;

 private:
  const SimScenario& scenario_;
  RecordStream& stream_;
  std::uint16_t channel_;
};

}  // namespace strata::apps
