// SPDX-License-Identifier: Apache-2.0
#pragma once
// Obstacles where the LiDAR has not looked, for the local planner's clearance grid. The map
// takes unknown space as free (within the Mid-360's view an obstacle returns points, and a
// ray with no return carves nothing, so unknown is mostly empty sky), but the Mid-360 sees
// nothing below -7 degrees: under the drone, unknown means never looked at. A planner that took
// that as free flew down onto the fire station's roof twice in the default scene's mission.
// Three sources of seeds, each an obstacle in a cell the map never observed:
//   - the prediction (add_predicted): each predicted point in an unobserved cell. Where the
//     map has observed a point's cell it knows better (free: the prediction is wrong there;
//     occupied: the map has the obstacle already), and the point is left out;
//   - the blind floor (add_blind_floor): in each column within `floor_radius` of the drone and
//     over the structure's footprint, walking down from the LiDAR's lower edge there (the
//     height a ray at -lower_fov_deg reaches at that distance) or from `ceiling` (the
//     structure's top and a margin) where that is lower, the first run of `floor_run`
//     unobserved cells. Down to it the column was seen free; below it nobody knows. Over the
//     structure the drone may fly level or climb, and descend below its top only into space
//     some scan has seen free. A run of one cell (the gaps left between rays) does not count.
//     Only over the footprint and below its top: a ray with no return carves nothing, so
//     little of the air below the drone was ever seen free, and a floor everywhere kept the
//     drone from every viewpoint below it (the small scene's mission gave them all up).
//   - the blind ceiling (add_blind_ceiling), the floor's mirror for a Mid-360 hung upside down
//     (it sees up to +7 degrees only): walking up from that edge, the first run of unobserved
//     cells, and only within `ceiling_band` of an obstacle the map has. An overhang above a
//     wall is never in view from under it: fire station seed 3 climbed along the west wall and
//     touched the upper storey's 0.8 m overhang. A ceiling over all the structure instead kept
//     the drone from viewpoints over the roof and along it (seed 3 stood at 91 % at 428 s).
// Cells within `radius` of a seed get their clearance lowered to the distance to it, by a
// bounded brushfire from the seeds (each cell keeps its nearest seed and passes it to its six
// neighbours while that is nearer than what they have), so the work is the volume within
// `radius` of the seeds, not seeds x sphere. Buffers are sized for the grid once; nothing
// allocates after the first call.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "flyco/topics/clearance_grid.hpp"

namespace flyco::mapping {

struct UnseenObstaclesConfig {
  float radius = 1.5F;          // m: the required clearance plus the optimiser's margin, with room for its gradient
  float lower_fov_deg = 7.0F;   // the LiDAR's lower edge below the horizon (Livox Mid-360: -7 to +52 degrees)
  float floor_radius = 10.0F;   // m around the drone (the local planner's horizon)
  int floor_run = 2;            // unobserved cells in a row that make a floor
  // The LiDAR's upper edge above the horizon, for the blind ceiling (an inverted Mid-360 sees
  // up to +7 degrees only).
  float upper_fov_deg = 52.0F;
  // m: the blind ceiling only where the map has an obstacle this near, that is beside a wall or
  // above its seen top: an overhang's reach from the wall under it plus the drone radius (the
  // fire station's upper storey juts 0.8 m). Farther out, and over a roof, unseen space above
  // is flown into as it is everywhere else.
  float ceiling_band = 1.5F;
  // m: over the drone the ceiling is no nearer than this, so the local planner, which keeps
  // 1.0 m (A*) and 0.85 m (the trajectory), can still fly level and down under it.
  float ceiling_above_body = 1.2F;
};

struct UnseenObstaclesStats {
  std::size_t predicted_seeds = 0, floor_seeds = 0, ceiling_seeds = 0, lowered_cells = 0;
};

class UnseenObstacles {
 public:
  explicit UnseenObstacles(UnseenObstaclesConfig config = {}) : config_(config) {}

  // Mapping thread, on a grid just exported: begin(), any of the add_ calls, then lower().
  void begin(const topics::ClearanceGrid& grid);
  std::size_t add_predicted(std::span<const Eigen::Vector3f> points, const topics::ClearanceGrid& grid);
  // `footprint`: the columns it applies to (world x, y), e.g. the predicted surface's extent;
  // `ceiling`: m, world z, no floor above it (the structure's top plus a margin).
  std::size_t add_blind_floor(const Eigen::Vector3f& drone, const Eigen::AlignedBox2f& footprint, float ceiling,
                              const topics::ClearanceGrid& grid);
  // The mirror of the floor for a LiDAR that cannot look up (inverted): in each column within
  // floor_radius over `footprint`, walking up from the LiDAR's upper edge there (or
  // ceiling_above_body over the drone where that is higher), the first run of floor_run
  // unobserved cells within ceiling_band of a mapped obstacle, below `top` (the structure's top
  // plus a margin). An overhang the drone climbs towards from below is never in view: beside a
  // wall, climbing is allowed only into space seen free.
  std::size_t add_blind_ceiling(const Eigen::Vector3f& drone, const Eigen::AlignedBox2f& footprint, float top,
                                const topics::ClearanceGrid& grid);
  void lower(topics::ClearanceGrid& grid);
  // The three for predicted points alone; returns how many cells became seeds.
  std::size_t apply(std::span<const Eigen::Vector3f> points, topics::ClearanceGrid& grid);

  const UnseenObstaclesStats& last() const { return stats_; }

 private:
  bool seed(const Eigen::Vector3i& cell, const Eigen::Vector3f& at);
  std::size_t cell_index(int x, int y, int z) const {  // into nearest_, x fastest as the grid's own
    return std::size_t(x) + std::size_t(size_.x()) * (std::size_t(y) + std::size_t(size_.y()) * std::size_t(z));
  }

  UnseenObstaclesConfig config_;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  std::vector<std::int32_t> nearest_;     // per grid cell: index into seeds_, -1 when none
  // Cells by their packed coordinates (pack_cell): the brushfire works on coordinates, and
  // recovering them from a flat index took three divisions per neighbour visited.
  std::vector<std::uint64_t> queue_, touched_;
  std::vector<Eigen::Vector3f> seeds_;
  UnseenObstaclesStats stats_;
};

}  // namespace flyco::mapping
