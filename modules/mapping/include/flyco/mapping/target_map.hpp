// SPDX-License-Identifier: Apache-2.0
#pragma once
// The target's own map: every voxel that perception ever labeled target, kept for the whole
// mission wherever the drone flies (the rolling local map forgets what scrolls out). The
// prediction stage reads it as points (paper, section "Multi-modal Surface Prediction": the
// partial target point cloud).
//
// A voxel enters with its first target vote and keeps counting target and non-target votes
// afterwards, so cross-modal refinement can take back a label that leaked (its share drops
// below `min_target_share` and it is no longer exported). Storage is a FixedHashMap allocated
// at construction: add() never allocates, and a full table is counted, not grown.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/platform/fixed_hash_map.hpp"

namespace flyco::mapping {

struct TargetMapConfig {
  double resolution = 0.1;          // m; the occupancy map's
  std::size_t capacity = 1 << 20;   // voxels: ~10,000 m^2 of surface at 0.1 m
  float min_target_share = 0.5F;    // exported when target votes / all votes reach this
};

struct TargetAddStats {
  std::uint32_t target_points = 0;
  std::uint32_t new_voxels = 0;
  std::uint32_t rejected = 0;     // non-finite or beyond the key range (+-104 km)
  std::uint32_t dropped_full = 0; // target points for new voxels that found the table full
};

struct TargetVoxel {
  Eigen::Vector3f centre;  // m, world
  float share = 0;         // target votes / all votes
};

class TargetMap {
 public:
  explicit TargetMap(TargetMapConfig config = {});

  // A scan's labeled points (world frame). Target points vote for their voxel, creating it;
  // non-target points vote against voxels that exist. Unlabeled points are ignored.
  TargetAddStats add(std::span<const LabeledPoint> points);

  // Voxels whose target share is at least min_target_share, appended to `out` (cleared first).
  // Walks the whole table: call at the prediction rate, not per scan.
  void export_voxels(std::vector<TargetVoxel>& out) const;

  std::size_t voxel_count() const { return votes_.size(); }  // ever labeled target, whatever the share now
  // Grows by one for every new voxel: the prediction stage asks again once enough arrived.
  std::uint64_t version() const { return votes_.size(); }
  float share(const Eigen::Vector3f& p) const;  // negative when never labeled target
  const TargetMapConfig& config() const { return config_; }

 private:
  struct Votes {
    std::uint16_t target = 0, other = 0;
  };
  TargetMapConfig config_;
  platform::FixedHashMap<Votes> votes_;
};

}  // namespace flyco::mapping
