// SPDX-License-Identifier: Apache-2.0
#pragma once
// The space the drone can get to, as the local planner's A* will search it: the map's
// clearance grid with the newest prediction as an obstacle where the map never looked (what
// scan_mission's after-export hook does to the local planner's grid), flood-filled from the
// drone (planning::ReachableSpace). On the map's grid alone the fill walked into the fire
// station under its roof, through the upper east wall that no scan had seen, to a viewpoint in
// a room the A* could not reach (seed 3 with --min-new-targets 10, 357 s; issue 8's note,
// session 35). Global thread; buffers are sized once.
#include <span>

#include "flyco/mapping/unseen_obstacles.hpp"
#include "flyco/planning/reachable_space.hpp"
#include "flyco/topics/clearance_grid.hpp"

namespace flyco::sim_app {

class ReachableWithPrediction {
 public:
  ReachableWithPrediction(const topics::ClearanceGridConfig& grid, const planning::ReachableSpaceOptions& options)
      : grid_(grid), space_(options) {}

  // `map`: the mapping stage's newest grid (the same size as configured); `predicted`: the
  // newest prediction's surface points (may be empty).
  void update(const topics::ClearanceGrid& map, std::span<const Eigen::Vector3f> predicted, const Eigen::Vector3f& drone) {
    grid_ = map;  // same size: the copy reuses the storage
    if (!predicted.empty()) unseen_.apply(predicted, grid_);
    space_.fill(grid_, drone);
  }
  const planning::ReachableSpace& space() const { return space_; }

 private:
  topics::ClearanceGrid grid_;
  mapping::UnseenObstacles unseen_;
  planning::ReachableSpace space_;
};

}  // namespace flyco::sim_app
