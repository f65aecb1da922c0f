// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mission-long copy of the map for the ground station and the deliverable: an OctoMap
// octree (compact, multi-resolution, read by octovis and every ROS tool) that follows the
// rolling window. OctoMap is the right tool for this copy, not for the 10 Hz update (see the
// mapping benchmark: its ray insertion is two orders of magnitude slower than OccupancyMap's).
//
// absorb() copies the log-odds of every voxel the window changed since the last call (whole
// dirty bricks) into the tree; call it at ~1 Hz and before every window move, or what scrolls
// out is lost. Labels go into a second tree holding the target voxels, so both files are plain
// `.bt` files: `<stem>.bt` (occupancy) and `<stem>_target.bt` (the target's voxels).
//
// Not real-time: tree updates allocate. Run it on the map-export thread or between missions.
#include <memory>
#include <string>

#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/mapping/target_map.hpp"
#include "flyco/platform/status.hpp"

namespace octomap {
class OcTree;
}

namespace flyco::mapping {

struct AbsorbStats {
  std::size_t voxels = 0;    // written into the tree
  std::size_t outside = 0;   // beyond OctoMap's key range (+-3.2 km at 0.1 m)
};

class MissionOctree {
 public:
  explicit MissionOctree(double resolution);
  ~MissionOctree();
  MissionOctree(const MissionOctree&) = delete;
  MissionOctree& operator=(const MissionOctree&) = delete;

  AbsorbStats absorb(OccupancyMap& map);
  // Replaces the target tree with the target map's current voxels.
  AbsorbStats absorb_targets(const TargetMap& targets);

  // Writes `<stem>.bt` and `<stem>_target.bt`, each through a temporary file renamed into place,
  // so a failed write never leaves a truncated map behind.
  platform::Status write(const std::string& stem);

  std::size_t occupied_leaves() const;
  std::size_t target_leaves() const;
  // Log-odds of the leaf at `p` (m, world); false when unknown.
  bool log_odds_at(const Eigen::Vector3f& p, float& log_odds) const;

 private:
  std::unique_ptr<octomap::OcTree> map_, target_;
  std::vector<TargetVoxel> scratch_;
};

}  // namespace flyco::mapping
