// SPDX-License-Identifier: Apache-2.0
#pragma once
// Surface completion from what a request holds, without a learned model: volumetric carving.
//
//  1. Prior volume: the observed points' footprint (2D convex hull) extruded from the ground
//     (or their lowest point) to their top, or above it as far as the frames' masks show the
//     target there from level or below (masked_top.hpp: a tank the LiDAR never saw) in each of
//     the last few requests (rise_persistence.hpp: one request's rise is most often a mask
//     bled past a roof's edge). Structures stand on the ground and rarely overhang their
//     footprint.
//  2. LiDAR free space: a ray from an observer to a point that no other observed surface
//     blocks crossed empty space; its cells are carved. The observed surface is dilated by
//     the point spacing first, so rays cannot slip between sparse samples of a wall.
//     Cells the onboard map has seen empty (the request's free-space grid) are carved too.
//  3. Silhouettes: cells that project into a frame away from its mask are not target (a
//     visual hull from the image crop and the further frames' masks). Behind the observed
//     surface the hidden volume reaches at most depth_per_width times the silhouette's local
//     thickness there, so a wall seen from the front keeps a body and a blade or truss
//     member stays thin (1.5 was best of 0.5-4 on tests/bench/bench_prediction). Any one
//     view carves; seen end-on a long block looks as thin as it is wide, so which views a
//     request holds swung the solid by a quarter from one prediction to the next (fire
//     station, seed 3). The variant depth_by_consensus lets the widest view decide.
//  4. Observed cells are always kept (paper: partial-surface consistency, observed parts must
//     not move); pieces of the prior left with no observed cell and under a small share of
//     the volume are dropped as floaters, and enclosed cavities are filled.
//  5. Space carving: a surface vertex that an observer had in line of sight, range and field
//     of view, with no observed point near, would have been seen; its unobserved cells are
//     carved and the solid remeshed (carving_rounds times).
//  6. The solid is meshed watertight (solid_mesher.hpp), vertices near planar observed patches
//     (planes fitted over snap_radius_spacings observed spacings; 5 was best of 3-8) are
//     snapped onto them, and the dense output is every observed point plus mesh samples
//     at spacing rho_min where nothing was observed, snapped the same way, none on
//     seen-through surface or on the face the structure stands on (the paper's
//     inference-time densification targets rho_min = 0.5 m).
//  7. The planner's mesh: the solid closed over openings no viewpoint fits through, and over
//     those the last few predictions closed (closure_memory.hpp), from a coarser copy of the
//     solid when the fine one has too many triangles.
//
// Hidden-point removal (Katz) is not applied: it removes points inside a cloud, and this
// predictor's output is the boundary of a solid, which has none; floaters are step 4.
#include <span>
#include <vector>

#include "flyco/prediction/closure_memory.hpp"
#include "flyco/prediction/predictor.hpp"
#include "flyco/prediction/rise_persistence.hpp"
#include "flyco/prediction/solid_mesher.hpp"
#include "flyco/prediction/voxel_grid.hpp"

namespace flyco::prediction {

class PointBuckets;  // src/point_buckets.hpp

struct GeometricPredictorConfig {
  double rho_min = 0.5;             // m, output point spacing (paper, Implementation Details)
  int max_cells_per_axis = 192;     // working grid, along its longest side
  std::size_t max_cells = 900000;   // and in all (time and memory grow with it)
  double min_cell = 0.25;           // m; finer cells add nothing at rho_min = 0.5 m
  float box_margin = 0.15F;         // normalised, around the observed points
  float silhouette_margin_px = 1;   // mask slack for segmentation error (px of a 252 px crop)
  double depth_per_width = 1.5;     // hidden depth behind a surface per unit of its seen width
  // true: a cell goes for its depth only when no view that judged it found it within depth (the
  // widest view decides); false: any one view carves it. Replaying the fire station's seed 3
  // requests (60-202 s), 3 of 142 successive predictions changed the solid by more than 10 %
  // against 10 with false, and tests/bench/bench_prediction scores both alike; yet the fire
  // station's missions were not faster with it (issue 8's note, session 31), so it is off.
  bool depth_by_consensus = false;
  double floater_share = 0.02;      // of the solid; smaller pieces without observations go
  std::size_t max_mesh_triangles = 20000;  // for the planner
  // m: the planner's mesh is closed over openings narrower than this (close_narrow_openings),
  // so that rooms the LiDAR saw through a window or door are not surface to scan. 2 m: a
  // viewpoint keeps the global planner's 1 m safe distance from the surface, so it fits through
  // no narrower. The dense output points keep the rooms. 0: off.
  double planning_min_opening = 2.0;
  // Predictions an opening the closure filled stays filled after the closure stops filling it
  // (closure_memory.hpp: one prediction's wider window does not send the planner into the
  // rooms). 0: no memory. Off for now: on the fire station (seed 1) 3 cut the route churn of
  // the first 300 s by two thirds, yet the whole mission took 718.7 s against 653.5 s without.
  int closure_hold = 0;
  std::uint32_t seed = 1;           // mesh sampling
  int carving_rounds = 2;           // of carving surface an observer saw through
  // The prior rises above the observed top as far as the frames' masks show the target there
  // from level or below (masked_top.hpp); false: the prior stops at the observed top.
  bool rise_to_masks = true;
  // Consecutive requests whose masks must all show the rise before the prior takes it (the
  // lowest of their masked tops; rise_persistence.hpp). 1: each request's own masks decide.
  // 3: replaying the fire station's seed 3 (589 requests), the solid's swings over 10 % fell
  // from 100 to 69 and 14 of the 15 flips a lone rise caused were held back; flown, that seed
  // took 541.9 s at 99.7 % against 589.4 s at 98.4 % (issue 8's note, session 32).
  int rise_persistence = 3;
  float snap_radius_spacings = 5;   // plane fits for snapping span this many observed spacings
  // Where an observer could see (Livox Mid-360: 360 degrees around, -7 to +52 degrees up).
  double observer_range = 40.0;             // m
  double observer_min_elevation_deg = -7.0;
  double observer_max_elevation_deg = 52.0;
};

struct GeometricPredictionStats {
  int cells[3] = {0, 0, 0};
  float cell = 0;                // normalised
  std::size_t prior_cells = 0, free_carved = 0, map_free_carved = 0, silhouette_carved = 0, depth_carved = 0, observed_cells = 0;
  std::size_t rays = 0, rays_blocked = 0, floaters_removed = 0, cavity_filled = 0, opening_filled = 0, opening_held = 0, solid_cells = 0, seen_but_empty = 0, visibility_carved = 0;
  int mesh_pooling = 1;
  float masked_rise = 0;         // normalised: how far the masks raised the prior over the observed top
  float masked_rise_held = 0;    // normalised: how much more this request's masks showed (rise_persistence)
  float ms_prior = 0, ms_free_space = 0, ms_silhouettes = 0, ms_cleanup = 0, ms_mesh_and_visibility = 0, ms_densify = 0;
};

class GeometricPredictor final : public Predictor {
 public:
  explicit GeometricPredictor(GeometricPredictorConfig config = {});
  std::string name() const override { return "geometric"; }
  platform::Status predict(const PredictionRequest& request, PredictedSurface& out) override;
  const GeometricPredictionStats& last_stats() const { return stats_; }

 private:
  // The prior volume: the observed points' convex hull in x, y, from `bottom` to `top`.
  struct Footprint {
    std::vector<cv::Point2f> hull;
    float bottom = 1e9F, top = -1e9F;  // normalised heights
  };
  static Footprint footprint(const PredictionRequest& r);
  void build_prior(const Footprint& f);
  void carve_free_space(const PredictionRequest& r, float spacing);
  void carve_silhouette(const PredictionRequest& r, const RequestCamera& camera, const cv::Mat1b& mask, float spacing);
  void carve_mapped_free_space(const FreeSpaceGrid& free_space);
  void remove_floaters();
  void fill_cavities();
  // The neighbourhood `observed` (the request's points) is bucketed at for snapping.
  float snap_radius(float cell, float spacing) const;
  // Moves points near a planar patch of observed points onto it (at most one cell along its
  // normal): where the target was seen, the surface passes through what was seen.
  void snap_to_observed(const PredictionRequest& r, const PointBuckets& observed, std::span<Eigen::Vector3f> points,
                        float cell) const;
  // The same for a mesh's vertices, leaving any triangle it would flatten as it was.
  void snap_mesh_to_observed(const PredictionRequest& r, const PointBuckets& observed, SolidMesh& mesh, float cell) const;
  void densify(const PredictionRequest& r, const SolidMesh& mesh, const std::vector<std::uint8_t>& contradicted,
               PredictedSurface& out) const;
  // Vertices that an observer had in line of sight, range and field of view with nothing
  // observed near them: the LiDAR would have seen a surface there, so no points go there.
  void mark_seen_but_empty(const PredictionRequest& r, const SolidMesh& mesh, float spacing, std::vector<std::uint8_t>& contradicted);

  GeometricPredictorConfig config_;
  GeometricPredictionStats stats_;
  VoxelGrid solid_, observed_, occluder_, free_, near_observed_, depth_vote_;
  SolidMesh mesh_;
  SolidMesherScratch mesher_;
  std::vector<std::int32_t> label_;
  std::vector<std::uint8_t> reached_, near_, before_closure_;
  ClosureMemory closure_memory_;
  RisePersistence rise_persistence_;
  std::vector<std::size_t> stack_;
};

}  // namespace flyco::prediction
