#include "strata/apps/truth_task.hpp"

#include "strata/apps/record_messages.hpp"

namespace strata::apps {

namespace {
constexpr std::size_t kSlots = 8;  // 80 ms of poses: four recorder periods
}

core::InitStatus TruthTask::attach_recorder(Recorder& recorder) {
  const std::size_t slot_bytes = core::ros2::encoded_size(pose_message("world", {}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
  STRATA_TRY(stream, recorder.add_stream("truth.pose", kSlots, slot_bytes));
  STRATA_TRY(channel, recorder.add_channel<core::ros2::PoseStamped>(
                          "/truth/pose", {{"strata.world", scenario_.world_name()}, {"strata.flight", scenario_.flight_name()}}));
  stream_ = stream;
  channel_ = channel;
  return core::Ok{};
}

void TruthTask::step(core::Timestamp now) {
  const sim::TrajectoryPoint p = scenario_.trajectory().at(now.to_seconds());
  if (output_ != nullptr && !output_->try_push(TimedPose{now, p.p_world_body_m, p.q_world_body})) ++drops_;
  if (stream_ != nullptr) stream_->record(channel_, now, pose_message("world", now, p.p_world_body_m, p.q_world_body));
}

}  // namespace strata::apps
