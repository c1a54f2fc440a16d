#include "strata/apps/truth_task.hpp"

namespace strata::apps {

namespace {
constexpr std::size_t kSlots = 8;  // 80 ms of poses: four recorder periods
}

core::InitResult<std::unique_ptr<TruthTask>> TruthTask::attach(const SimScenario& scenario, Recorder& recorder) {
  const std::size_t slot_bytes = core::ros2::encoded_size(core::ros2::PoseStamped{{{}, "world"}, {}});
  STRATA_TRY(stream, recorder.add_stream("truth.pose", kSlots, slot_bytes));
  STRATA_TRY(channel, recorder.add_channel<core::ros2::PoseStamped>(
                          "/truth/pose", {{"strata.world", scenario.world_name()}, {"strata.flight", scenario.flight_name()}}));
  return std::make_unique<TruthTask>(scenario, *stream, channel);
}

void TruthTask::step(core::Timestamp now) {
  const sim::TrajectoryPoint p = scenario_.trajectory().at(now.to_seconds());
  core::ros2::PoseStamped msg;
  msg.header = {core::ros2::to_ros_time(now), "world"};
  msg.pose.position = {p.p_world_body_m.x(), p.p_world_body_m.y(), p.p_world_body_m.z()};
  msg.pose.orientation = {p.q_world_body.x(), p.q_world_body.y(), p.q_world_body.z(), p.q_world_body.w()};
  stream_.record(channel_, now, msg);
}

}  // namespace strata::apps
