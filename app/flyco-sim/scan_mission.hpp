// SPDX-License-Identifier: Apache-2.0
#pragma once
// flyco-sim's main job: the whole onboard loop against a scene in lockstep. Perception and
// mapping on the mapping thread, prediction (the ground station's predictor behind the
// simulated link, the onboard one as fallback), 1 Hz global planning, 20 Hz local planning,
// 50 Hz control, and the 10 Hz mission from the prompt to the landing; then the delivery
// folder and the report.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flyco/hal/sim/scene.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/mission/mission_config.hpp"

namespace flyco::sim_app {

inline constexpr double kSupportRadiusM = 1.0;  // ScanMissionOptions::mark_support_m when unset
inline constexpr double kSupportCellM = 0.25;   // ScanMissionOptions::support_cell_m when unset
inline constexpr int kMinNewTargets = 10;       // ScanMissionOptions::min_new_targets when unset

struct ScanMissionOptions {
  std::string out = "flyco-sim-out";
  double max_time_s = 1500;  // simulated; the paper's success limit
  bool onboard_only = false;  // no ground station: the onboard predictor from the start
  std::vector<std::pair<double, double>> link_outages;  // s, simulated: the ground link down
  std::uint64_t seed = 0;  // 0: the scene as written; else take-off, box, noise and model failures drawn from it
  std::optional<std::array<int, 4>> box;  // the user's box on the first frame instead of the scene's (x0, y0, x1, y1 px)
  // The benchmark's variants: the upper bound (the true closed surface as the prediction) and
  // the paper's ablations.
  std::string true_mesh;        // path of the target's closed mesh; empty: our predictors
  bool consistency = true;      // false: consistency off (Algorithm 2's reuse, seeding, matching)
  bool viewpoints_fixed = true; // false: viewpoints as free waypoints in the local planner
  bool synchronous = false;     // true: global planning on the local planner's thread, serially
  // Variant: surface is planned for once this many successive predictions have it within the
  // tolerance (planning::NewSurfaceHoldConfig). 1, no hold, is what the benchmark flies: on the
  // fire station a hold of 2 made seed 1 slower, not faster (issue 8's note, session 27).
  std::size_t new_surface_predictions = 1;
  double new_surface_tolerance_m = 1.0;
  // Variant: cells either side within which what the camera saw counts as observed for the
  // planner (planning::CameraCoverageConfig::planner_reach); 1 is what the benchmark flies.
  int observed_reach_cells = 1;
  // Variant: views a target needs before the planner leaves it
  // (planning::CameraCoverageConfig::planner_views); 1 is what the benchmark flies.
  int planner_views = 1;
  // Variant: a camera mark counts only for the targets in its own cell, for the planner and the
  // completion measure alike (planning::CameraCoverageConfig::planner_reach and completion_reach
  // 0; the recheck credits surface a new prediction moved). false is what the benchmark flies.
  bool own_cell_marks = false;
  // The requests carry the space around the target the map has seen empty, and the predictor
  // carves it (ScanLoopConfig::map_free_space). On by default since session 42: without it the
  // footprint's prism stood 1-3 m over a gable roof's eaves, which the predictor's own carving
  // (rays from at most 32 sampled LiDAR positions to the request's points, eight views'
  // silhouettes, a few rounds of visibility carving) left standing, and the house row's ours
  // spent its last 100-190 s sending the camera at that air. Over 5 seeds (results/trial-map-free-space)
  // the house row took 319.3 s against 395.1 s, the shed 116.9 s against 120.8 s, the fire
  // station was level (412.7 s against 412.6 s); on the water tower the drone now scans between
  // the legs, and the way home from under the tank needed its own fix (way_out_from_under).
  // flyco-sim --no-map-free-space turns it off.
  bool map_free_space = true;
  // Variant, off in the benchmark: both predictors carve hidden depth only where no view keeps
  // it (prediction::GeometricPredictorConfig::depth_by_consensus); on the fire station (seeds
  // 1-2) both were slower (issue 8's note, session 31).
  bool depth_consensus = false;
  // Consecutive requests whose frames' masks must all show the prior's rise above the observed
  // top before both predictors take it (GeometricPredictorConfig::rise_persistence); unset:
  // the predictor's default.
  std::optional<int> rise_persistence;
  // Eq. 12's m for the global planner (GlobalPlannerConfig::matched_groups); unset: its default.
  std::optional<int> matched_groups;
  std::optional<double> match_radius_m;  // GlobalPlannerConfig::match_radius; unset: its default
  std::optional<double> normal_radius_m;  // GlobalPlannerConfig::target_normal_radius; unset: its default
  // The closed loop's defaults from here to min_new_targets, with mission::MissionConfig's windowed
  // completion at 0.97, were adopted together after the support trial (issue 8, session 39;
  // tests/bench/missions/results/trial-support/): ours 412.6 s / 97.4 % on the fire station
  // (worst seed 95.3 %) and 120.8 s / 98.7 % on the shed (97.0 %), 1.10x and 1.16x the upper
  // bound flown the same way, against 1.29x and 1.17x before. Each has a flag that turns it off.
  //
  // The global planner places no viewpoint where the drone cannot get to from where it is
  // (ScanLoopConfig::reachable_viewpoints_only). Alone, at the old defaults, it was slower on the
  // fire station (491.1 s against 469.4 s, 5 seeds; session 35); with min_new_targets 10 it keeps
  // viewpoints out of the rooms behind the bay doors, where seed 1 had ended in the planner failsafe.
  bool reachable_viewpoints_only = true;
  // The camera record keeps its views and asks them again about each new prediction's unmarked
  // targets (planning::CameraCoverageConfig::view_log), so a seen wall the prediction moves by a
  // few cells still counts as seen.
  bool recheck_views = true;
  // Views count (and are rechecked) only for the targets within this many metres of a mapped
  // target point (ScanLoopConfig::support_marks, support_radius); unset: kSupportRadiusM; 0: all
  // targets, the views of the predictor's guesses too.
  std::optional<double> mark_support_m;
  // Variant, given instead of mark_support_m: every view counts, and only the recheck is limited
  // to the targets within this many metres of a mapped target point.
  std::optional<double> recheck_support_m;
  // The support mask from one mapped point per cell of this many metres (ScanLoopConfig::
  // support_cell); unset: kSupportCellM; 0: from every target voxel.
  std::optional<double> support_cell_m;
  // With mark support: the planner reads imaged, still unmapped surface as observed
  // (ScanLoopConfig::imaged_guess_observed).
  bool imaged_guess_observed = true;
  // Variant: completion counts only the surface a viewpoint could see (ScanLoopConfig::
  // completion_within_reach). Not yet flown on five seeds: on the fire station's seed 1 it
  // flew the same flight, with the final onboard estimate 0.08 points higher.
  bool completion_within_reach = false;
  // The camera record's views are the frames the image recorder keeps, not every segmented frame
  // (ScanLoopConfig::views_as_delivered), so "two views" are two delivered images.
  bool delivered_views = true;
  // Open targets a viewpoint must see to be kept (ViewpointOptions::min_new_targets); unset:
  // kMinNewTargets. The planner library's 3 left the fire station's plateaus and ledges with
  // groups of one or two viewpoints each seeing a handful of targets (session 34).
  std::optional<int> min_new_targets;
  // Both predictors close the planner's mesh over openings narrower than this
  // (GeometricPredictorConfig::planning_min_opening); unset: the predictor's default.
  std::optional<double> min_opening_m;
  // Not empty: every prediction request sent to the ground is also written there (wire bytes,
  // request-<id>.req) for bench_prediction --replay.
  std::string record_requests;
  // true: the delivery gets route_targets.csv, each route's viewpoints and the surface points
  // each was chosen to cover (RouteTargetsRecord; 260 MB on the fire station).
  bool record_route_targets = false;
  // true: the delivery gets coverage_targets.csv, the last prediction's targets the completion
  // measure counts with the views the camera record credits each, to set against the
  // evaluation's missed cells (plots/missed_points.csv).
  bool record_coverage = false;
  // true: over the predicted structure, space below the LiDAR's lower edge that no scan saw
  // free is an obstacle (mapping::UnseenObstacles). Off by default: on the small scene it kept
  // the drone from every roof viewpoint below its height (see issue 8's notes).
  bool blind_floor = false;
  std::optional<hal::LidarMount> lidar_mount;  // instead of the scene's [lidar] mount
  // The two-stage baseline (Plan3D paradigm): a lawnmower over the target's true extent plus
  // two_stage_margin_m, the target picked by a perfect segmenter, one offline coverage plan.
  bool two_stage = false;
  double two_stage_margin_m = 10;
  // The exploration baseline (Star-Searcher paradigm) in a box around the target's true
  // extent: 1, the tight box (the paper's Z1: 5 m out, 5 m above); 2, the loose one (Z2: 15 m
  // out, 10 m above); 0: not this baseline.
  int explore_box = 0;
  std::string method_name() const {
    if (two_stage) return "two-stage";
    if (explore_box == 1) return "explore-z1";
    if (explore_box == 2) return "explore-z2";
    if (!true_mesh.empty()) return "upper-bound";
    if (!consistency) return "no-consistency";
    if (!viewpoints_fixed) return "free-viewpoints";
    if (synchronous) return "synchronous";
    if (blind_floor) return "blind-floor";
    return "ours";
  }
  mission::MissionConfig mission;
};

// Returns the process exit code: 0 when the mission landed with its delivery written, 1 when
// it flew but did not end well, 2 when it could not start (e.g. a refused prompt).
int run_scan_mission(const hal::sim::Scene& scene, const hal::sim::World& world, std::uint32_t target,
                     const ScanMissionOptions& options);

}  // namespace flyco::sim_app
