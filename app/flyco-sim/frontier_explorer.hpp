// SPDX-License-Identifier: Apache-2.0
// The exploration baseline (the Star-Searcher paradigm, issue 8 item 5a): explore all unknown
// space inside the user's box, frontier by frontier, and aim the camera at every surface the
// map discovers there, with no notion of which structure is the target. Written for the
// benchmark on the same map and local planner as ours, not as a port of Star-Searcher: its
// frontiers are free cells of the clearance grid next to unobserved ones, binned into cubes;
// its surfaces are occupied cells binned the same way. Each global cycle it routes the drone,
// nearest first, through
//   - a point in each frontier bin not yet visited (a bin the drone came within
//     `visit_radius` of is done: what is still unobserved there the LiDAR cannot resolve, the
//     sky above or the blind cone below),
//   - a viewpoint `view_distance` out from each surface bin no camera frame has seen yet,
//     looking at it,
//   - the centre of each part of the box the grid's window has never covered.
// A goal the local planner gave up on is done as well, and so is a surface goal the drone has
// hovered at for `dwell_cycles` cycles without the camera seeing the surface: the gimbal tilts
// at most 30 degrees up, so the underside of an overhang is never in view from below it, and
// nearest first the drone would stay there for the rest of the mission (the fire station,
// seed 1: 850 s at one eave). When none is left, nothing reachable is left to see and the
// mission returns.
#pragma once
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "flyco/perception/camera_view.hpp"
#include "flyco/planning/global_planning_stage.hpp"
#include "flyco/planning/local_planner.hpp"
#include "flyco/topics/clearance_grid.hpp"

namespace flyco::sim_app {

struct ExplorationConfig {
  Eigen::AlignedBox3f box;         // world: what is to be explored
  float bin = 2.0F;                // m, frontier and surface bins
  float visit_radius = 3.0F;       // m: a frontier bin this close to the drone is done
  float view_distance = 5.0F;      // m, from a surface bin to its viewpoint
  float free_clearance = 1.0F;     // m: a frontier cell has room for the drone
  float min_height = 2.5F;         // m, lowest goal
  float seen_range = 8.0F;         // m: a surface bin in a frame's view within this range is seen
  std::size_t max_goals = 48;      // per route
  float dwell_radius = 1.5F;       // m: the drone is at a surface goal's viewpoint
  int dwell_cycles = 5;            // cycles there (1 Hz; the gimbal turns 100 degrees in 5 s) before it is done unseen
};

class FrontierExplorer {
 public:
  explicit FrontierExplorer(ExplorationConfig config) : config_(config) {}

  // Global thread. A camera frame: the surface bins in its view are seen.
  void see(const perception::CameraView& view);
  // The newest grid: frontiers and surfaces inside the box; the window it covers.
  void map(const topics::ClearanceGrid& grid, const Eigen::Vector3f& drone);
  // The route from `drone` through what is left; `given_up` marks goals done. Returns the
  // goals in it (0: exploration finished).
  std::size_t route(const Eigen::Vector3f& drone, const planning::UnreachablePoints& given_up, float given_up_radius,
                    planning::GlobalPath& out);

  std::size_t surfaces() const { return surfaces_.size(); }
  std::size_t frontiers() const { return frontiers_.size(); }

 private:
  using Key = std::int64_t;
  Key key_of(const Eigen::Vector3f& p) const;
  Eigen::Vector3f centre_of(Key k) const;
  struct Frontier {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero(), towards_unknown = Eigen::Vector3f::Zero();
    int cells = 0;
  };
  struct Surface {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero(), outward = Eigen::Vector3f::Zero();
    int cells = 0;
    int dwell = 0;      // cycles the drone spent at its viewpoint
    bool seen = false;  // or done without being seen (given up, dwelt at)
  };
  struct Goal {
    Eigen::Vector3f at;
    float pitch = 0, yaw = 0;
    Key key = 0;
    int kind = 0;  // 0 frontier, 1 surface, 2 window
  };

  ExplorationConfig config_;
  std::unordered_map<Key, Frontier> frontiers_;  // this cycle's
  std::unordered_map<Key, Surface> surfaces_;    // every one discovered
  std::unordered_set<Key> done_frontiers_, windowed_;
  std::vector<Goal> goals_;
};

}  // namespace flyco::sim_app
