// Any bytes as a benchmark .relations file: relations with finite values and unit rotations, or a
// "relations fuzz.relations: ..." error, never a crash; accepted relations are also evaluated against a
// short trajectory (interpolation, skipped relations, the statistics).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "strata/estimator/eval/relations.hpp"

namespace ev = strata::estimator::eval;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = ev::parse_relations(text, "fuzz.relations");
  if (!parsed.ok()) {
    if (parsed.error().message.rfind("relations fuzz.relations: ", 0) != 0) __builtin_trap();
    return 0;
  }
  for (const ev::Relation& r : parsed.value()) {
    if (!r.p_1_2_m.allFinite() || std::fabs(r.q_1_2.norm() - 1.0) > 1e-9) __builtin_trap();
  }
  using strata::core::Timestamp;
  using strata::estimator::Quat;
  using strata::estimator::Vec3;
  const ev::Trajectory trajectory = {
      {Timestamp::from_ns(0), Vec3(0, 0, 0), Quat::Identity()},
      {Timestamp::from_ns(1'500'000'000), Vec3(1, 2, 0), Quat(0, 0, 0, 1)},
      {Timestamp::from_ns(100'000'000'000), Vec3(-3, 2, 1), Quat(0.5, 0.5, 0.5, 0.5)}};
  const auto metric = ev::compute_relations_metric(trajectory, parsed.value());
  if (!metric.ok()) {
    if (metric.error().message.rfind("relations: none of the ", 0) != 0) __builtin_trap();
    return 0;
  }
  // Statistics may overflow for relations of 1e300 m, so only the bookkeeping and the angles are checked.
  const ev::RelationsMetric& m = metric.value();
  if (m.used + m.skipped != parsed.value().size() || m.errors.size() != m.used) __builtin_trap();
  for (const ev::RelationError& e : m.errors) {
    if (!(e.rotation_rad >= 0.0 && e.rotation_rad <= 3.14159266)) __builtin_trap();
  }
  return 0;
}
