// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two-stage baseline's routes (the Plan3D paradigm, issue 8 item 5b): a lawnmower over the
// user's area first, then an offline coverage plan of what that pass saw, each flown once.
// Both are fixed lists of points; RouteProgress trims what the drone has flown so that each
// global cycle hands the local planner what is left (a hold in between must not start a pass
// over from its first point).
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "flyco/planning/global_planning_stage.hpp"
#include "flyco/planning/local_planner.hpp"

namespace flyco::sim_app {

struct LawnmowerConfig {
  float height = 5.0F;        // m: low enough that an upright Mid-360 (-7 to +52 degrees) sees the walls
  float lane_spacing = 10.0F; // m between lanes
  float point_step = 5.0F;    // m between the points of a lane
  float camera_pitch = -0.5F; // rad: the gimbal looks ahead and down
};

// Lanes along x across `area` (world x, y), spaced lane_spacing in y, flown back and forth,
// starting at the corner nearest `from`. Every point is a viewpoint (index in order), so a
// point inside a building is given up by the local planner like any unreachable viewpoint.
std::vector<planning::GlobalPathPoint> lawnmower(const Eigen::AlignedBox2f& area, const Eigen::Vector2f& from,
                                                 const LawnmowerConfig& config = {});

// Which points of a fixed route are done: the drone came within `reach` of one (then all
// before it are done too: the route is flown in order), or the local planner gave it up.
class RouteProgress {
 public:
  explicit RouteProgress(float reach = 1.0F) : reach_(reach) {}
  void reset(std::vector<planning::GlobalPathPoint> route);
  // Global thread, each cycle.
  void update(const Eigen::Vector3f& drone, const planning::UnreachablePoints& given_up, float given_up_radius);
  std::size_t left() const { return route_.size() - done_; }
  bool finished() const { return done_ == route_.size(); }
  // The points not yet done, as a route for the local planner (at most GlobalPath::kCapacity).
  void remaining(planning::GlobalPath& out) const;

 private:
  std::vector<planning::GlobalPathPoint> route_;
  std::size_t done_ = 0;  // the first done_ points are flown
  float reach_;
};

}  // namespace flyco::sim_app
