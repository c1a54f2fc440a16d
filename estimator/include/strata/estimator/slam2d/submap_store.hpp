#pragma once
// The submaps of 2D SLAM in fixed memory. Like Cartographer's active submaps, two submaps grow at once:
// every inserted scan goes into both; a new one starts when the newer has `insertions_per_submap`
// scans, and the older finishes at twice that. Growing submaps use full-size grids from a few slots;
// a finished one is cropped to its observed cells and copied into one arena sized at start-up (when the
// arena is full the submap keeps its place in the graph but is not searched for loop closures, counted).
// The precomputed grids for loop-closure search are built on demand into a small least-recently-used cache.
#include "strata/core/status.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"
#include "strata/estimator/slam2d/precomputation_grid.hpp"
#include "strata/estimator/slam2d/probability_grid.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace strata::estimator::slam2d {

struct SubmapStoreConfig {
  double resolution_m = 0.05;
  int active_cells = 2048;          // side of a growing submap's grid
  int insertions_per_submap = 90;
  int max_submaps = 256;
  std::size_t finished_arena_cells = 64U << 20;  // all finished submaps together (2 bytes a cell)
  int precomputation_depth = 7;
  int precomputation_slots = 8;
  float hit_probability = 0.55F;
  float miss_probability = 0.49F;
};

struct Submap2d {
  Pose2d T_local_submap;  // translation only: the origin of the submap's first scan
  ProbabilityGrid grid;   // in the local frame
  int insertions = 0;
  int first_node = -1;
  int last_node = -1;
  int graph_index = -1;   // set by the owner
  bool finished = false;
  bool searchable = false;  // finished and kept in the arena
  int slot = -1;            // growing-grid slot while not finished
};

struct SubmapStoreCounters {
  std::uint64_t cells_skipped = 0;     // hits outside a grid, or marker scratch full
  std::uint64_t arena_full = 0;        // finished submaps not kept for loop closure
  std::uint64_t precomputations = 0;   // cache misses
};

class SubmapStore {
 public:
  core::InitStatus init(const SubmapStoreConfig& config, std::size_t max_cells_per_scan);

  int submap_count() const { return static_cast<int>(submaps_.size()); }
  Submap2d& submap(int id) { return submaps_[static_cast<std::size_t>(id)]; }
  const Submap2d& submap(int id) const { return submaps_[static_cast<std::size_t>(id)]; }
  // The growing submaps, oldest first (0, 1 or 2 of them).
  std::span<const int> active() const { return {active_, active_count_}; }
  // The submap scans are matched against: the oldest growing one, or -1 before the first scan.
  int matching_submap() const { return active_count_ > 0 ? active_[0] : -1; }

  struct Insertion {
    int created = -1;   // a submap started by this insertion, or -1
    int finished = -1;  // a submap finished by it, or -1
    std::size_t inserted_into = 0;
    int into[2] = {-1, -1};
    bool ok = true;     // false when no submap could be started (max_submaps)
  };
  // Inserts a scan (points in the local frame, taken from `origin_m`) as node `node`.
  Insertion insert(std::span<const Eigen::Vector2f> points_local, const Eigen::Vector2d& origin_m, int node);

  // The precomputed grids of a searchable submap, built now unless cached; nullptr when it does not fit.
  const PrecomputationStack* precomputation(int id);
  bool precomputation_cached(int id) const;

  const SubmapStoreCounters& counters() const { return counters_; }

 private:
  void finish(int id);

  SubmapStoreConfig config_;
  OddsUpdateTable hit_{0.55F};
  OddsUpdateTable miss_{0.49F};
  std::vector<Submap2d> submaps_;
  std::vector<std::uint16_t> slot_cells_;   // 3 growing-grid slots
  bool slot_used_[3] = {false, false, false};
  std::vector<std::uint16_t> arena_;
  std::size_t arena_used_ = 0;
  std::vector<std::uint32_t> touched_;
  int active_[2] = {-1, -1};
  std::size_t active_count_ = 0;

  std::vector<PrecomputationStack> stacks_;
  std::vector<int> stack_submap_;
  std::vector<std::uint64_t> stack_used_;
  std::uint64_t use_clock_ = 0;
  SubmapStoreCounters counters_;
};

}  // namespace strata::estimator::slam2d
