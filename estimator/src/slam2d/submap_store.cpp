#include "strata/estimator/slam2d/submap_store.hpp"

#include <algorithm>
#include <string>

namespace strata::estimator::slam2d {

namespace {
constexpr int kSlots = 3;
}

core::InitStatus SubmapStore::init(const SubmapStoreConfig& config, std::size_t max_cells_per_scan) {
  if (config.active_cells < 16 || config.active_cells > 16384 || config.insertions_per_submap < 1 ||
      config.max_submaps < 1 || !(config.resolution_m > 0.0) || config.precomputation_depth < 1 ||
      config.precomputation_depth > 10 || config.precomputation_slots < 1 ||
      !(config.hit_probability > 0.5F && config.hit_probability < 1.0F) ||
      !(config.miss_probability > 0.0F && config.miss_probability < 0.5F)) {
    return core::InitError{core::ErrorCode::config_error,
                           "slam2d: submaps need a positive resolution, 16..16384 cells a side, at least one "
                           "insertion, submap and cache slot, depth 1..10, hit probability in (0.5, 1) and miss in (0, 0.5)"};
  }
  config_ = config;
  hit_ = OddsUpdateTable(config.hit_probability);
  miss_ = OddsUpdateTable(config.miss_probability);
  const std::size_t side = static_cast<std::size_t>(config.active_cells);
  submaps_.clear();
  submaps_.reserve(static_cast<std::size_t>(config.max_submaps));
  slot_cells_.assign(side * side * kSlots, kUnknownCell);
  arena_.assign(config.finished_arena_cells, kUnknownCell);
  arena_used_ = 0;
  touched_.clear();
  touched_.reserve(max_cells_per_scan);
  active_count_ = 0;
  stacks_.assign(static_cast<std::size_t>(config.precomputation_slots), PrecomputationStack{});
  // A cached stack fits any finished submap that fits a growing grid.
  for (PrecomputationStack& s : stacks_) {
    s.reserve(side * side, config.active_cells, config.active_cells, config.precomputation_depth);
  }
  stack_submap_.assign(stacks_.size(), -1);
  stack_used_.assign(stacks_.size(), 0);
  counters_ = {};
  return core::Ok{};
}

SubmapStore::Insertion SubmapStore::insert(std::span<const Eigen::Vector2f> points_local, const Eigen::Vector2d& origin_m,
                                           int node) {
  Insertion out;
  const bool need_new = active_count_ == 0 ||
                        submaps_[static_cast<std::size_t>(active_[active_count_ - 1])].insertions ==
                            config_.insertions_per_submap;
  if (need_new) {
    int slot = -1;
    for (int s = 0; s < kSlots; ++s) {
      if (!slot_used_[s]) {
        slot = s;
        break;
      }
    }
    if (slot < 0 || submaps_.size() == submaps_.capacity() || active_count_ == 2) {
      out.ok = false;
    } else {
      slot_used_[slot] = true;
      Submap2d& s = submaps_.emplace_back();
      s.slot = slot;
      s.T_local_submap = Pose2d{origin_m.x(), origin_m.y(), 0.0};
      const double half_m = 0.5 * config_.active_cells * config_.resolution_m;
      const GridLimits limits{config_.resolution_m, origin_m.x() - half_m, origin_m.y() - half_m, config_.active_cells,
                              config_.active_cells};
      const std::size_t side = static_cast<std::size_t>(config_.active_cells);
      s.grid.attach(std::span<std::uint16_t>(slot_cells_.data() + static_cast<std::size_t>(slot) * side * side, side * side),
                    limits);
      out.created = static_cast<int>(submaps_.size()) - 1;
      active_[active_count_++] = out.created;
    }
  }
  for (std::size_t k = 0; k < active_count_; ++k) {
    Submap2d& s = submaps_[static_cast<std::size_t>(active_[k])];
    counters_.cells_skipped += s.grid.insert(points_local, origin_m, hit_, miss_, touched_);
    ++s.insertions;
    if (s.first_node < 0) s.first_node = node;
    s.last_node = node;
    out.into[out.inserted_into++] = active_[k];
  }
  if (active_count_ > 0 &&
      submaps_[static_cast<std::size_t>(active_[0])].insertions >= 2 * config_.insertions_per_submap) {
    out.finished = active_[0];
    finish(active_[0]);
    active_[0] = active_[1];
    --active_count_;
  }
  return out;
}

void SubmapStore::finish(int id) {
  Submap2d& s = submaps_[static_cast<std::size_t>(id)];
  s.finished = true;
  ProbabilityGrid cropped;
  const std::span<std::uint16_t> free_cells(arena_.data() + arena_used_, arena_.size() - arena_used_);
  if (s.grid.crop_into(free_cells, cropped)) {
    arena_used_ += cropped.limits().cell_count();
    s.grid = cropped;
    s.searchable = cropped.limits().cell_count() > 0;
  } else {
    ++counters_.arena_full;
    s.grid = ProbabilityGrid{};
    s.searchable = false;
  }
  slot_used_[s.slot] = false;
  s.slot = -1;
}

bool SubmapStore::precomputation_cached(int id) const {
  return std::find(stack_submap_.begin(), stack_submap_.end(), id) != stack_submap_.end();
}

const PrecomputationStack* SubmapStore::precomputation(int id) {
  if (id < 0 || id >= submap_count() || !submaps_[static_cast<std::size_t>(id)].searchable) return nullptr;
  ++use_clock_;
  std::size_t oldest = 0;
  for (std::size_t k = 0; k < stacks_.size(); ++k) {
    if (stack_submap_[k] == id) {
      stack_used_[k] = use_clock_;
      return &stacks_[k];
    }
    if (stack_used_[k] < stack_used_[oldest]) oldest = k;
  }
  ++counters_.precomputations;
  stack_submap_[oldest] = -1;
  if (!stacks_[oldest].build(submaps_[static_cast<std::size_t>(id)].grid)) return nullptr;
  stack_submap_[oldest] = id;
  stack_used_[oldest] = use_clock_;
  return &stacks_[oldest];
}

}  // namespace strata::estimator::slam2d
