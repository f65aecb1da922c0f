// SPDX-License-Identifier: Apache-2.0
#pragma once
// Route determination (paper, "Route determination in parallel"): the viewpoints are split into
// groups along a skeleton of the mesh, groups wider than R_g or whose members cannot all see one
// another are split again, and two ATSPs give the route: the group order starting from the
// drone, then the order inside each group (solved in parallel). Costs are flight times: distance
// at v_max or the gimbal's turn at its rate limit, whichever is longer; where the straight line
// between two viewpoints crosses the mesh, the length is the shortest path over a roadmap of
// mutually visible viewpoints, and that path's nodes become the route's intermediate waypoints.
#include <Eigen/Core>
#include <cstdint>
#include <cmath>
#include <vector>

#include "flyco/planning/atsp.hpp"
#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/platform/worker_pool.hpp"

namespace flyco::planning {

struct RouteOptions {
  float group_radius = 8.0F;   // m, R_g (paper, Implementation Details)
  // The cost model's vehicle: the limits the local planner flies by (TrajectoryLimits; paper,
  // Implementation Details: 1 m/s, gimbal 20 deg/s). Faster numbers here make the route's time
  // an underestimate and, worse, weigh a turn of the camera too lightly against a metre of
  // travel, so the order sweeps the camera back and forth.
  float max_speed = 1.0F;                       // m/s
  float yaw_rate = float(20.0 * M_PI / 180.0);  // rad/s, the gimbal's heading rate limit
  float pitch_rate = float(20.0 * M_PI / 180.0);  // rad/s
  float roadmap_radius = 16.0F;  // m, longest roadmap edge between mutually visible viewpoints
  // m above the mesh's top for the way over it (where the roadmap knows no way round): the
  // viewpoints' safe distance (1 m) and the local planner's clearance (0.85 m) with room.
  float over_mesh_clearance = 2.0F;
  std::size_t lloyd_iterations = 4;
  // Both levels are small (tens of nodes): a bound on kicks ends the search long before the
  // solver's default 20 ms, at no loss measured on the office building (see bench_global_planner).
  AtspOptions group_order = bounded_atsp(1000);  // the first-level ATSP
  AtspOptions within_group = bounded_atsp(100);  // the second-level ATSPs
  // A last local search over the joined route after the matched groups (not in the paper):
  // the per-group paths are entered at the member nearest the previous group and end anywhere,
  // which leaves 10-20% of length on the table between groups; off with max_kicks = 0.
  AtspOptions refine = bounded_atsp(500);  // 200: most of the gain; 2000: 2% shorter for 15 ms more

  // Exact only up to 9 nodes here: Held-Karp's table doubles per node (13 nodes: 0.8 MB to zero
  // per group, a fifth of the christ cycle), and the local search finds those optima anyway.
  static AtspOptions bounded_atsp(std::size_t kicks) {
    AtspOptions o;
    o.max_kicks = kicks;
    o.exact_up_to = 9;
    return o;
  }
};

struct ViewpointGroup {
  std::vector<std::uint32_t> members;  // viewpoint indices
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
};

struct RouteWaypoint {
  Viewpoint pose;
  long viewpoint = -1;  // index of the viewpoint it is, or -1 for an intermediate waypoint
};

struct GlobalRoute {
  std::vector<ViewpointGroup> groups;
  std::vector<std::uint32_t> group_sequence;  // group indices in flight order
  std::size_t fixed_groups = 0;               // leading group_sequence entries not ordered by the ATSP: the lead's, the matched
  std::vector<std::uint32_t> order;           // viewpoint indices in flight order
  std::vector<RouteWaypoint> path;            // from the drone: viewpoints and waypoints between
  double flight_time = 0;                     // s, by the cost model, from the drone
  double length = 0;                          // m, along `path` from the drone
  // Legs of `path` the roadmap knows no way round: flown over the mesh's top, or, where one end
  // is shut in by the mesh (no free column up from it or its side's nodes, nor within 8 m of
  // it), straight through it (the local planner is left to find a way).
  std::size_t legs_over_mesh = 0, legs_through_mesh = 0;
};

// A skeleton of the mesh from its inliers: their minimum spanning tree over edges that stay
// inside the mesh (so it follows the structure's branches), cut into pieces no longer than
// `piece_length`. Returns each inlier's piece.
std::vector<std::uint32_t> skeleton_pieces(const std::vector<Eigen::Vector3f>& inliers, const TriangleBvh& bvh,
                                           float piece_length);

// Groups: viewpoints go to the piece of their nearest inlier (or, when `seeds` are given, start
// from those centroids: Algorithm 2's consistency seeding), a few Lloyd steps, then every group
// wider than R_g or not mutually visible is split in two until none is.
std::vector<ViewpointGroup> group_viewpoints(const std::vector<Viewpoint>& viewpoints,
                                             const std::vector<Eigen::Vector3f>& inliers,
                                             const std::vector<std::uint32_t>& inlier_piece,
                                             const std::vector<Eigen::Vector3f>& seeds, const TriangleBvh& bvh,
                                             const RouteOptions& options);

// Cost in seconds from a to b flown straight.
double flight_time(const Viewpoint& a, const Viewpoint& b, const RouteOptions& options);
// Seconds from a to the point `end` flown straight (no view to turn to there).
double time_to(const Viewpoint& a, const Eigen::Vector3f& end, const RouteOptions& options);

// The local search over a joined route: order[0, keep) stays, the rest is reordered as an open
// path from order[keep - 1] (or the drone), starting from its current order, ending where it
// is cheapest to go on to `end` (null: anywhere).
platform::Status refine_order(const Viewpoint& drone, const std::vector<Viewpoint>& viewpoints, std::size_t keep,
                              const TriangleBvh& bvh, const RouteOptions& options, const Eigen::Vector3f* end,
                              std::vector<std::uint32_t>& order);

// `fixed_prefix` are groups that must come first, in that order (the sequence matching of
// Algorithm 2); the rest are ordered by the first-level ATSP from the last of them (or from the
// drone). `lead` (a viewpoint index, or -1): the viewpoint the drone is flying to, which the
// route starts with; its group goes first, ahead of the fixed prefix. `end` (may be null): where
// the drone goes after the last viewpoint (the mission's way home); the route is ordered for
// its time plus the leg from its last viewpoint to there (not in the paper, whose path ends
// anywhere: a mission's flight time includes the return, and a viewpoint on the way home is
// best left for last). `pool` may be null (everything on the calling thread).
platform::Status plan_route(const Viewpoint& drone, const std::vector<Viewpoint>& viewpoints,
                            std::vector<ViewpointGroup> groups, const std::vector<std::uint32_t>& fixed_prefix, long lead,
                            const TriangleBvh& bvh, const RouteOptions& options, const Eigen::Vector3f* end,
                            platform::WorkerPool* pool, GlobalRoute& out);

}  // namespace flyco::planning
