// SPDX-License-Identifier: Apache-2.0
#pragma once
// Incremental Euclidean distance field over the occupancy map's window (paper: ESDF from the
// OGM, after FIESTA). Each voxel keeps the offset to its closest obstacle voxel; changes of
// occupancy start two waves (the dynamic brushfire of Lau et al., as DynamicEDT3D uses): a
// raising wave that resets the voxels whose obstacle disappeared, run to completion first so no
// stale obstacle is left, then a lowering wave from new obstacles and from the raised region's
// rim. Waves travel through the 6-neighbourhood, as FIESTA does by default: a closest-obstacle
// offset carried that way is exact to within a small fraction of a voxel (measured in the unit
// tests against brute force) at a quarter of the 26-neighbourhood's cost. Only voxels within
// `max_distance` of an obstacle are touched, so an update costs what changed, not the window.
//
// Distances are unsigned (occupied voxels read 0): LiDAR obstacles are one-voxel shells with
// unknown interiors, so a negative inside distance would carry no information. Unknown space
// counts as free here; the planner decides what unknown means. Offsets are int8, so
// max_distance is at most 12.7 m at 0.1 m. When the map's window moves, the slabs that scrolled
// in are reset at the next update(). Storage is allocated at construction; update() does not
// allocate.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flyco/mapping/occupancy_map.hpp"

namespace flyco::mapping {

struct DistanceFieldConfig {
  float max_distance = 1.5F;  // m; beyond this every query reads max_distance (radius 0.55 m + margin)
  std::size_t queue_capacity = 1 << 20;
};

struct DistanceUpdateStats {
  std::uint32_t lowered = 0;
  std::uint32_t raised = 0;
  bool queue_overflow = false;  // the update was cut short; distances may be too large
};

class DistanceField {
 public:
  DistanceField(const OccupancyMap& map, DistanceFieldConfig config = {});

  // Applies the map's last changed_voxels(). Call after every OccupancyMap::integrate().
  DistanceUpdateStats update();

  // Distance (m) from `p` to the nearest occupied voxel centre, capped at max_distance.
  float distance(const Eigen::Vector3f& p) const;
  // Distance and its gradient by central differences (unit-free direction of increase).
  float distance_and_gradient(const Eigen::Vector3f& p, Eigen::Vector3f& gradient) const;

  // The same for the centre of voxel `v` (global voxel coordinates), without the float-to-voxel
  // conversion: for sweeps over many voxels.
  float voxel_distance(const Eigen::Vector3i& v) const;
  // Asks the cache for voxel v's entry ahead of voxel_distance(v) (a sweep's next brick).
  void prefetch(const Eigen::Vector3i& v) const {
    if (map_.contains(v)) __builtin_prefetch(&offsets_[map_.slot(v)]);
  }

  float max_distance() const { return config_.max_distance; }

 private:
  static constexpr std::int8_t kNone = -128;
  struct Offset {
    std::int8_t x = kNone, y = 0, z = 0;
    std::uint8_t unused = 0;  // keeps the entry 4 bytes
  };
  struct Voxel {
    int x, y, z;
  };
  bool has_obstacle(const Offset& o) const { return o.x != kNone; }
  // A FIFO over preallocated storage; push() reports overflow instead of growing.
  class VoxelQueue {
   public:
    explicit VoxelQueue(std::size_t capacity) : items_(capacity) {}
    bool push(const Voxel& v);
    bool pop(Voxel& v);
    bool empty() const { return size_ == 0; }

   private:
    std::vector<Voxel> items_;
    std::size_t head_ = 0, size_ = 0;
  };
  void follow_window();
  void raise_around(const Voxel& v, DistanceUpdateStats& stats);
  void lower_around(const Voxel& v, const Voxel& obstacle, DistanceUpdateStats& stats);

  const OccupancyMap& map_;
  DistanceFieldConfig config_;
  float max_voxels_;  // max_distance in voxels
  std::vector<Offset> offsets_;
  VoxelQueue raise_queue_, lower_queue_;
  Eigen::Vector3i window_origin_;  // the map's window when offsets_ was last brought up to date
};

}  // namespace flyco::mapping
