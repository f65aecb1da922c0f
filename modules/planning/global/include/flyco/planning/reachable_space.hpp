// SPDX-License-Identifier: Apache-2.0
#pragma once
// The free space the drone can fly to from where it is: a flood fill over the mapping stage's
// clearance grid through the cells the local planner's A* would pass (clearance at least its
// safe radius; within its escape distance of the drone, at least the drone's own radius), so
// that the global planner places no viewpoint where no path leads. Without it a room seen by
// the LiDAR through a window, open in one prediction, drew viewpoints inside the building that
// the local planner could not reach, and the mission ended in its failsafe (fire station with
// viewpoints that must see 10 targets, seeds 1 and 3; issue 8's note, session 34).
//
// The grid covers a box around the drone; beyond it nothing is known and the planner is
// optimistic, as it is about unknown space: every point outside the box counts reachable, and
// once the fill reaches the box's sides or top, so does every passable cell there that the map
// has observed (a way round outside the box is assumed). Observed only: where the box cuts a
// building, its inside on the face is space no scan has seen, and taking it as open air let
// the fill into the building from the face. Nothing below a floor height is passable: ground the
// LiDAR never saw has no occupied voxel, and through such a patch the fill would pass under the
// ground and up into a building through the floor nobody mapped.
//
// A point counts reachable when a reached cell lies among its 27 nearest (a viewpoint 1 m from
// a wall, the planner's safe distance, may sit in a cell whose stored clearance is just below
// the safe radius) and the fill's way to that cell is no longer than detour_factor times the
// straight distance plus detour_allowance. The local planner's A* searches only a few metres
// round the box of its start and goal, so a way in through a gap far round the building is one
// it never finds; and such a gap is mostly a wall no scan has seen yet, which the map closes as
// the drone gets there. Without the bound the fill walked 42 m round the fire station, in
// through its unseen upper west wall, to viewpoints 3.4 m from the drone inside the building,
// and the local planner gave them up one by one for a minute (seed 1 with --min-new-targets 10,
// 284 s; issue 8's note, session 36). Way lengths are counted in 6-connected steps from the
// drone; a cell first reached from the box's faces starts at its straight distance from the
// drone (the way round outside the box is taken as straight), and the steps from there are
// counted in the order the fill meets cells, an upper bound on the shortest way.
//
// Buffers for the grid's size are allocated on the first fill and reused; a fill of the
// default 134 x 134 x 50 grid visits at most 0.9 M cells.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flyco/topics/clearance_grid.hpp"

namespace flyco::planning {

struct ReachableSpaceOptions {
  float safe_radius = 0.75F;      // m, the local planner's A* safe radius
  float min_radius = 0.55F;       // m, the drone's radius, enough within escape_distance of the drone
  float escape_distance = 1.0F;   // m
  float floor_height = 1.0F;      // m, world z (the ground at 0): no cell centre below it is passable
  // The longest way the fill may take to a point: detour_factor x its straight distance plus
  // detour_allowance. 2 covers the 6-connected steps' excess over a straight line (up to
  // sqrt(3)) with room to go round an obstacle; the allowance is twice the A*'s 3 m margin
  // round its box, with 2 m more.
  float detour_factor = 2.0F;
  float detour_allowance = 8.0F;  // m
};

class ReachableSpace {
 public:
  explicit ReachableSpace(ReachableSpaceOptions options = {}) : options_(options) {}

  // Fills from `drone` over `grid`. The grid is read only during the fill: queries use the
  // reached cells and the grid's placement kept here. When the fill finds no cell
  // with the safe radius (the drone boxed in, or off the grid, or a non-finite position),
  // nothing is judged: every point counts reachable until the next fill.
  void fill(const topics::ClearanceGrid& grid, const Eigen::Vector3f& drone);
  // Whether the drone can get to p (see above); true before the first fill.
  bool reachable(const Eigen::Vector3f& p) const;

  bool judged() const { return judged_; }             // the last fill decides reachable()
  std::size_t reached_cells() const { return queue_.size(); }  // each reached cell is queued once
  bool reached_box_face() const { return reached_face_; }

 private:
  std::size_t index(int x, int y, int z) const;  // into steps_, x fastest as the grid's own
  bool passable(int x, int y, int z) const;  // from drone_, as the A* passes cells
  // Marks the cell reached `steps` from the drone and queues it, if it is passable (and, with
  // observed_only, observed) and not reached yet.
  void visit(int x, int y, int z, std::uint16_t steps, bool observed_only = false);

  ReachableSpaceOptions options_;
  const topics::ClearanceGrid* grid_ = nullptr;  // during fill() only
  // The filled grid's placement, for the queries.
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  float resolution_ = 1.0F;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  Eigen::Vector3f drone_ = Eigen::Vector3f::Zero();  // where the last fill started
  static constexpr std::uint16_t kUnreached = 0xFFFF;
  std::vector<std::uint16_t> steps_;    // per cell: the fill's way there in cell steps, or kUnreached
  std::vector<std::uint32_t> queue_;    // cell indices, each pushed once
  bool judged_ = false, reached_face_ = false;
};

}  // namespace flyco::planning
