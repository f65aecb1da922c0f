// SPDX-License-Identifier: Apache-2.0
#pragma once
// One consistency-aware global planning cycle (paper, Algorithm 2): configuration space from the
// inliers, reuse of last cycle's viewpoints (Eq. 11), viewpoint generation (Eq. 10), skeleton
// grouping seeded with last cycle's centroids, matching of the first m groups of the last
// sequence (Eq. 12), and the two-level route. The planner keeps what the next cycle needs; a
// switch turns every consistency step off (the paper's ablation). No threads of its own beyond
// an optional pool for the per-group routes; the 1 Hz thread that calls it is the runtime's.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/inside_tests.hpp"
#include "flyco/planning/missed_target_record.hpp"
#include "flyco/planning/route_planning.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"
#include "flyco/platform/status.hpp"
#include "flyco/platform/worker_pool.hpp"

namespace flyco::planning {

struct GlobalPlannerConfig {
  CameraModel camera;
  InlierOptions inliers;
  ViewpointOptions viewpoints;
  RouteOptions route;
  // m, coverage targets on the mesh surface; zero: 0.14 x the viewing distance (0.7 m at 5 m),
  // the same number of targets per camera footprint at any range.
  float target_spacing = 0.0F;
  float effective_target_spacing() const {
    return target_spacing > 0 ? target_spacing : 0.14F * viewpoints.viewing_distance;
  }
  // m: each target's normal is averaged over the targets within this (smoothed_normals.hpp),
  // so that a staircase facet of the voxel-built prediction is judged by its wall's normal.
  // 0: the facet normals. A variant for now (flyco-sim --normal-radius).
  float target_normal_radius = 0.0F;
  bool consistency = true;         // Algorithm 2's reuse, seeding and matching
  std::size_t matched_groups = 2;  // m (paper, Implementation Details)
  // m: a group of the last sequence is matched (Eq. 12) only to a current group within this
  // chamfer distance of it; one farther than that ends the matching. Zero: R_g. The paper gives
  // no bound. With R_g (8 m), once the first group was flown a neighbour up to 8 m off stood in
  // for it, cycle after cycle, and the matched second group waited behind it: fire station
  // seed 1 held a group 20 m away second for 55 s while the drone went the other way, and
  // flew 318 m against the upper bound's 254 m. The same group from one cycle to the next was
  // within 2 m there (its viewpoints carried over, a few flown or added); the stand-ins were
  // 4.9-5.7 m off. 5 seeds with 2 m: fire station 469.4 s (seed 1: 402.1 s), shed 125.0 s;
  // with R_g: 489.2 s (seed 1: 487.3 s) and 122.9 s (issue 8's note, session 33).
  float match_radius = 2.0F;
  float effective_match_radius() const { return match_radius > 0 ? match_radius : route.group_radius; }
  // m: within this of the last route's first viewpoint the drone has reached it, and that
  // viewpoint is no longer held first (see PreviousViewpoints::lead). Without a release, a
  // viewpoint whose view the camera missed on arrival would head every route for ever.
  float lead_release_radius = 1.5F;
  // Each cycle the drone spends within lead_release_radius of the last route's first viewpoint
  // counts a miss against what that viewpoint was to see and the camera still has not; targets
  // missed often enough are no longer planned for (see MissedTargetRecord), with or without
  // consistency, so that no viewpoint holds the route for a view the camera cannot take.
  MissedTargetConfig missed;
  std::size_t workers = 0;         // extra threads for the per-group routes (0: the caller only)
};

struct PlannerInput {
  const SurfaceMesh* mesh = nullptr;
  const ObservedSurface* observed = nullptr;  // may be null
  const ObstacleField* obstacles = nullptr;   // may be null
  Viewpoint drone;                            // where the aircraft and gimbal are now
  // Where the drone goes once the route is flown (the way home), or null: the route is ordered
  // to end where that leg is short (see plan_route).
  const Eigen::Vector3f* route_end = nullptr;
  // The local planner has flown past the last route's first viewpoint (by its progress along
  // that route), however far from it: that lead is released as reached. For the ablation whose
  // optimiser moves the viewpoints (viewpoints as free waypoints), where the drone passes a lead
  // farther off than lead_release_radius and consistency would otherwise hold it first cycle
  // after cycle (fire station seed 1 reached it 7 times in 954 cycles, and ran to the scan limit).
  bool lead_passed = false;
};

struct CycleStats {
  double prepare_ms = 0;     // mesh check, normals, BVH, coverage targets
  double inliers_ms = 0;     // configuration space (Eqs. 8-9)
  double viewpoints_ms = 0;  // reuse, candidates, visibility, pruning
  double grouping_ms = 0;    // skeleton and groups
  double route_ms = 0;       // matching and both ATSP levels
  double total_ms = 0;
  std::size_t surface_targets = 0;  // coverage targets on the whole mesh
  std::size_t targets = 0, coverable = 0;  // of those, not yet observed; of those, seen by a safe candidate
  std::size_t reused = 0;   // viewpoints carried over from the last cycle
  std::size_t unreachable = 0;  // candidates and carried-over viewpoints ruled out for no way to them
  std::size_t matched = 0;  // leading groups matched to the last sequence
  std::size_t missed = 0;   // targets the last route's first viewpoint was to see, unseen with the drone there
  std::size_t written_off_cells = 0;  // surface cells no longer planned for, all cycles so far
  LeadOutcome lead = LeadOutcome::kNoLead;  // the last route's first viewpoint, this cycle
  InlierStats inliers;
};

struct GlobalPlan {
  std::vector<Viewpoint> viewpoints;
  std::vector<std::uint8_t> reused;  // per viewpoint
  GlobalRoute route;
  CycleStats stats;
};

class GlobalPlanner {
 public:
  explicit GlobalPlanner(GlobalPlannerConfig config = {});

  // Errors (and no route, the history left as it was): a degenerate mesh (see check_mesh), a
  // non-finite drone pose, no inlier found.
  platform::Status plan(const PlannerInput& input, GlobalPlan& out);

  // Forget the last cycle (a new target, or the mission restarted).
  void reset() {
    history_ = {};
    missed_.clear();
  }
  const GlobalPlannerConfig& config() const { return config_; }
  // Per viewpoint of the last plan (GlobalPlan::viewpoints), the unobserved surface points it
  // was chosen to cover; empty before the first plan. For research records (flyco-sim
  // --record-route-targets): which surface each route went after.
  const std::vector<std::vector<Eigen::Vector3f>>& last_covered() const { return history_.viewpoints.observations; }

 private:
  struct History {
    bool valid = false;
    PreviousViewpoints viewpoints;
    float mean_edge = 0;
    std::vector<Eigen::Vector3f> centroids;
    std::vector<std::vector<Eigen::Vector3f>> sequence;  // viewpoint positions of each group, in flight order
  };

  GlobalPlannerConfig config_;
  std::unique_ptr<platform::WorkerPool> pool_;
  History history_;
  MissedTargetRecord missed_;
  // The last route's first viewpoint (kept with or without consistency), or null.
  const Viewpoint* last_first() const {
    const long lead = history_.viewpoints.lead;
    return history_.valid && lead >= 0 && std::size_t(lead) < history_.viewpoints.viewpoints.size()
               ? &history_.viewpoints.viewpoints[std::size_t(lead)]
               : nullptr;
  }
};

// Symmetric chamfer distance between two point sets (CD_d of Eq. 12): the mean of the two
// one-directional means.
float chamfer_distance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b);

float mean_edge_length(const SurfaceMesh& mesh);

}  // namespace flyco::planning
