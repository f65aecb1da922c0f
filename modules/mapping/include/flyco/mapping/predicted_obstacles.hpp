// SPDX-License-Identifier: Apache-2.0
#pragma once
// The predicted surface as an obstacle where the LiDAR has not looked. The Mid-360 sees
// nothing below -7 degrees, so a roof under the drone stays unknown in the map, and a planner
// that takes unknown space as free flies down into it (the default scene's mission touched the
// fire station's roof that way). The prediction knows the roof is there: each predicted point
// that lies in a cell the map never observed becomes an obstacle in the local planner's
// clearance grid, and cells within `radius` of it get their clearance lowered to the distance
// to it. Where the map has observed a point's cell it knows better (free: the prediction is
// wrong there; occupied: the map has the obstacle already), and the point is left out.
//
// Distances by a bounded brushfire from the seeds (each cell keeps its nearest seed and passes
// it to its six neighbours while that is nearer than what they have), so the work is the
// volume within `radius` of the seeds, not seeds x sphere. Buffers are sized for the grid
// once; apply() does not allocate after the first call.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "flyco/topics/clearance_grid.hpp"

namespace flyco::mapping {

struct PredictedObstaclesConfig {
  float radius = 1.5F;  // m: the required clearance plus the optimiser's margin, with room for its gradient
};

class PredictedObstacles {
 public:
  explicit PredictedObstacles(PredictedObstaclesConfig config = {}) : config_(config) {}

  // Mapping thread, after the grid was exported. Returns how many cells became seeds.
  std::size_t apply(std::span<const Eigen::Vector3f> points, topics::ClearanceGrid& grid);

 private:
  PredictedObstaclesConfig config_;
  std::vector<std::int32_t> nearest_;     // per grid cell: index into seeds_, -1 when none
  std::vector<std::uint32_t> queue_, touched_;
  std::vector<Eigen::Vector3f> seeds_;
};

}  // namespace flyco::mapping
