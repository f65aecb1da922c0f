// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scanning half of the closed loop (paper, Fig. 2): the target map goes to prediction, the
// predicted surface to the 1 Hz global planner, whose route the mission hands to the local
// planner. Three threads touch it, each through its own method:
//   mapping thread (10 Hz), after_mapping(): once a second, the target map's voxels and the
//     places they were seen from go out as a snapshot (triple buffer), and the clearance
//     around the drone as a grid for the global planner's obstacle checks;
//   prediction thread (10 Hz), prediction_cycle(): the prediction client (ground station
//     through `link`, the onboard predictor as its fallback) on the newest snapshot and the
//     segmented frames;
//   global thread (1 Hz), global_cycle(): the newest prediction as the planner's mesh, the
//     camera frames since the last cycle into the coverage record, the places the local
//     planner gave up on as obstacles, one planning cycle.
// What the mission needs from it is published in atomics (figures()).
//
// The two-stage baseline (ScanLoopConfig::two_stage; the Plan3D paradigm, issue 8 item 5b)
// runs on the same threads without prediction: the global thread hands out a lawnmower over
// the area, and once it is flown, one offline coverage plan on a height-field model of the
// target voxels that pass mapped (the segmenter's target, ground truth in this variant,
// standing in for the manual segmentation), flown to its end. The exploration baseline
// (ScanLoopConfig::exploration; the Star-Searcher paradigm, item 5a) routes the drone through
// the frontiers and unseen surfaces of a box (frontier_explorer.hpp), also without prediction.
#include <atomic>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flyco/delivery/image_recorder.hpp"
#include "flyco/hal/flight_controller.hpp"
#include "flyco/mapping/mapping_stage.hpp"
#include "flyco/mapping/seen_free_grid.hpp"
#include "flyco/perception/segmented_frame_buffer.hpp"
#include "flyco/planning/camera_coverage_record.hpp"
#include "flyco/planning/cell_thinner.hpp"
#include "flyco/planning/clearance_grid_map.hpp"
#include "flyco/planning/global_planning_stage.hpp"
#include "flyco/planning/imaged_guess_observed.hpp"
#include "flyco/planning/local_planner.hpp"
#include "flyco/planning/local_planning_stage.hpp"
#include "flyco/planning/new_surface_hold.hpp"
#include "flyco/planning/point_kd_tree.hpp"
#include "flyco/planning/seeable_surface.hpp"
#include "flyco/platform/triple_buffer.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/prediction_client.hpp"
#include "flyco/prediction/request_builder.hpp"
#include "flyco/prediction/view_spread_frames.hpp"
#include "frontier_explorer.hpp"
#include "reachable_with_prediction.hpp"
#include "survey_route.hpp"

namespace flyco::sim_app {

struct ScanFigures {
  std::uint64_t target_voxels = 0;
  std::uint64_t predictions = 0;     // surfaces taken by the global planner
  double prediction_change_m = 0;    // newest vs the one before (NaN for the first)
  double predicted_coverage = 0;     // share of the newest predicted surface the camera saw
  int viewpoints_left = -1;          // in the newest route; -1 before the first
  bool on_fallback = false;          // the prediction client runs the onboard predictor
};

struct TwoStageConfig {
  Eigen::AlignedBox2f area;  // world x, y: where the lawnmower flies
  LawnmowerConfig lawnmower;
  float model_cell = 0.5F;   // m, the height field's columns
};

struct ScanLoopConfig {
  prediction::PredictionClientConfig client;
  prediction::GeometricPredictorConfig onboard_predictor;
  // Viewpoints no lower than 2.5 m: with the drone radius, the trajectory's clearance and
  // tracking error, 1 m (the planner's own floor) put flights at the ground.
  planning::GlobalPlannerConfig planner = [] {
    planning::GlobalPlannerConfig c;
    c.viewpoints.min_height = 2.5F;
    return c;
  }();
  planning::CameraCoverageConfig coverage;
  // Set: the camera record takes only the frames this capture policy keeps, the delivered
  // images' rule (delivery::ImageRecorder), so that its "two views" are two delivered images as
  // the paper's completeness counts them. Unset: every segmented frame (about 9 a second, ten
  // times the images delivered) is a view, and two frames a tenth of a second apart count twice.
  std::optional<delivery::CaptureConfig> views_as_delivered;
  // m; > 0: only the targets within this distance of a mapped target point are rechecked
  // (with the record's view log, coverage.view_log) and, with support_marks, marked by views.
  // Elsewhere the surface is the predictor's guess, and views credit the guess (the shed's
  // seed 5, with trial B's flags: 87.7 % completeness with every target rechecked, 96.9 % with
  // 1 m; issue 8, session 38). With support_marks a view of guessed surface leaves no mark to
  // outlive the guess; the kept views credit that surface once the LiDAR has mapped it.
  // 0: every target is rechecked and marked.
  float support_radius = 0;
  bool support_marks = false;
  // m; > 0: the mask is made from one mapped point per cell of this size (planning::CellThinner),
  // not from every target voxel: the k-d tree of all of them (165,000-230,000 on the fire
  // station) took 35 ms to build once per prediction, about a full planning cycle. 0: all.
  float support_cell = 0;
  // With support_marks: the planner reads imaged guessed surface (seen by a view, no mapped
  // point within support_radius) as observed (planning::ImagedGuessObserved), so that it does
  // not keep viewpoints for what the camera has imaged and the LiDAR not yet reached.
  bool imaged_guess_observed = false;
  // true: what completion counts leaves out the surface no viewpoint the planner may place
  // could see (planning::seeable_from_above with the planner's camera and lowest viewpoint),
  // besides the bottom along the ground: the house row's floor undersides, 0.3-0.75 m up, held
  // ours' estimate under the threshold until the coverage saturated (issue 8, session 40).
  bool completion_within_reach = false;
  topics::ClearanceGridConfig obstacle_grid{0.3F, {134, 134, 50}};  // 40 x 40 x 15 m around the drone
  float target_spacing = 0;  // m, coverage targets on the predicted mesh; 0: the planner's
  // Surface only the newest predictions have waits before it is planned for; off by default.
  planning::NewSurfaceHoldConfig new_surface_hold{.tolerance = 1.0F, .predictions = 1};
  // m: no viewpoint this close to a place the local planner gave up on. Beyond the local
  // planner's own radius (1 m), so a new viewpoint is not left out there as well.
  float given_up_clearance = 1.5F;
  // true: no viewpoint where the drone cannot get to from where it is through the obstacle grid
  // (planning::ReachableSpace), such as a room behind a window. The closed loop only. Off by
  // default: see ScanMissionOptions::reachable_viewpoints_only.
  bool reachable_viewpoints_only = false;
  planning::ReachableSpaceOptions reachable;
  // Where the mission flies after the scan (above the take-off point at the return height):
  // each route is ordered to end near it. None: routes end anywhere.
  std::optional<Eigen::Vector3f> route_end;
  std::string text;          // the user's prompt, sent with each request
  std::optional<TwoStageConfig> two_stage;  // set: the two-stage baseline instead of the closed loop
  std::optional<ExplorationConfig> exploration;  // set: the exploration baseline instead
  // true: a route's first viewpoint counts reached once the local planner has flown past it
  // (planning::PlannerInput::lead_passed). For the free-viewpoints ablation only: with the
  // viewpoints fixed the drone flies through each, and the distance alone decides.
  bool release_passed_lead = false;
  // true: the space around the target the LiDAR has seen empty goes with each prediction
  // request (mapping::SeenFreeGrid), and the predictor carves it. false: requests carry none,
  // and the grid is not allocated. On: see ScanMissionOptions::map_free_space.
  bool map_free_space = true;
  mapping::SeenFreeGridConfig seen_free;
  double map_resolution = mapping::OccupancyMapConfig{}.resolution;  // m, the mapping stage's
  float seen_free_margin = 6.0F;  // m around the target's voxels (the request's box reaches ~0.3 of its radius past them)
};

class ScanLoop {
 public:
  ScanLoop(ScanLoopConfig config, prediction::PredictionLink& link, perception::SegmentedFrameBuffer& frames);
  // Members point at members (imaged_guess_ at coverage_ and mapped_tree_): it stays where it is made.
  ScanLoop(const ScanLoop&) = delete;
  ScanLoop& operator=(const ScanLoop&) = delete;

  // Mapping thread, after each cycle.
  void after_mapping(const mapping::MappingStage& mapping, const hal::FcTelemetry& t, platform::Nanos now);
  // Prediction thread, ~10 Hz.
  void prediction_cycle(platform::Nanos now);
  // Global thread, 1 Hz. `drone`: where the aircraft and gimbal are now; `local`: the local
  // planner's published statistics (the viewpoints it gave up, its progress along the route).
  void global_cycle(const planning::Viewpoint& drone, const planning::LocalStageStats& local, platform::Nanos now);

  const platform::LatestValue<planning::GlobalPath>& routes() const { return routes_; }
  ScanFigures figures() const;

  // After the threads stopped.
  const prediction::PredictionClient& client() const { return client_; }
  const planning::GlobalPlanningStage& stage() const { return stage_; }
  // The surface the local planner treats as an obstacle where the map has not looked: the
  // newest prediction (two-stage: its offline model, once planned).
  std::shared_ptr<const prediction::PublishedPrediction> prediction() const {
    if (config_.exploration) return nullptr;
    return config_.two_stage ? offline_model_.load() : client_.latest();
  }
  const planning::CameraCoverageRecord& coverage() const { return coverage_; }
  // The newest prediction's targets the completion measure counts (the bottom along the ground left out).
  const planning::CoverageTargets& completion_targets() const { return completion_targets_; }
  const std::vector<double>& coverage_history() const { return coverage_history_; }  // per global cycle

 private:
  // Whether the local planner has flown past the first viewpoint of the route last published.
  bool passed_lead(const planning::LocalStageStats& local) const;
  // The planner's route end (ScanLoopConfig::route_end), or null.
  const Eigen::Vector3f* route_end() const { return config_.route_end ? &*config_.route_end : nullptr; }
  struct TargetSnapshot {
    std::vector<Eigen::Vector3f> points;     // m, world: target voxel centres
    std::vector<Eigen::Vector3f> observers;  // m, world: where the LiDAR was when it saw new target
    mapping::SeenFreeGrid free_space;        // a copy of seen_free_ (not anchored: none)
    std::uint64_t version = 0;
  };
  class GridObstacles final : public planning::ObstacleField {
   public:
    const topics::ClearanceGrid* grid = nullptr;
    const std::vector<Eigen::Vector3f>* given_up = nullptr;
    float given_up_clearance = 0;
    const planning::ReachableSpace* space = nullptr;  // null: every place counts reachable
    // Outside what the map knows the planner is optimistic; the local planner sees to safety.
    // Near a place the local planner could not reach, nothing is safe.
    float clearance(const Eigen::Vector3f& p) const override {
      if (given_up != nullptr)
        for (const auto& q : *given_up)
          if ((p - q).squaredNorm() < given_up_clearance * given_up_clearance) return 0.0F;
      return grid != nullptr && grid->known(p) ? grid->clearance(p) : 5.0F;
    }
    bool reachable(const Eigen::Vector3f& p) const override { return space == nullptr || space->reachable(p); }
  };
  // Mapping thread: whether requests carry the seen-free space, and its update around the target.
  bool wants_seen_free(const mapping::OccupancyMap& map) const;
  void update_seen_free(const mapping::OccupancyMap& map, const Eigen::AlignedBox3f& target, const Eigen::Vector3f& drone);
  void take_prediction(const prediction::PublishedPrediction& p);
  void take_mesh(planning::SurfaceMesh mesh);
  // Whether anything reads supported_: the recheck (with a view log) or the marks.
  bool uses_support() const {
    return config_.support_radius > 0 && (config_.support_marks || config_.coverage.view_log > 0);
  }
  void find_supported();  // supported_ for targets_, from the newest mapped points
  // The targets a view may mark: with support_marks, the supported ones; else all (empty).
  std::span<const std::uint8_t> marks_allowed() const {
    return config_.support_marks ? std::span<const std::uint8_t>(supported_) : std::span<const std::uint8_t>();
  }
  // Whether the planner reads imaged guessed surface as observed (imaged_guess_observed; it
  // needs the marks' mask).
  bool guesses_observed() const { return config_.imaged_guess_observed && config_.support_marks && config_.support_radius > 0; }
  void recheck_views();   // the record's recheck of targets_, of the supported ones with a support radius
  void record_frames();
  void record_coverage();      // the share of the surface's completion targets the camera saw, published
  void publish_route(platform::Nanos now);  // route_ as the next route
  void two_stage_cycle(const planning::Viewpoint& drone, const planning::UnreachablePoints& given_up, platform::Nanos now);
  void exploration_cycle(const planning::Viewpoint& drone, const planning::UnreachablePoints& given_up, platform::Nanos now);

  ScanLoopConfig config_;
  perception::SegmentedFrameBuffer& frames_;
  // Mapping thread.
  platform::TripleBuffer<TargetSnapshot> snapshots_;
  platform::TripleBuffer<topics::ClearanceGrid> obstacle_grids_;
  // The target voxels' centres for the global thread, when it uses them (uses_support()).
  platform::TripleBuffer<std::vector<Eigen::Vector3f>> mapped_points_;
  std::vector<mapping::TargetVoxel> voxels_;
  std::vector<Eigen::Vector3f> observers_;
  mapping::SeenFreeGrid seen_free_;
  platform::Nanos next_snapshot_{0};
  std::uint64_t last_version_ = 0;
  // Prediction thread.
  prediction::GeometricPredictor onboard_;
  prediction::RequestBuilder builder_;
  prediction::PredictionClient client_;
  std::vector<perception::SegmentedFrame> request_frames_;
  prediction::ViewSpreadFrames spread_frames_;  // the request's views from round the target, besides the newest
  const TargetSnapshot* snapshot_ = nullptr;
  platform::Nanos prediction_now_{0};
  // Global thread.
  planning::GlobalPlanningStage stage_;
  planning::CameraCoverageRecord coverage_;
  planning::SurfaceMesh mesh_;
  planning::TriangleBvh bvh_;
  planning::CoverageTargets targets_;
  planning::CoverageTargets completion_targets_;  // targets_ less the bottom along the ground
  planning::TriangleBvh previous_bvh_;             // the prediction before mesh_, for its movement
  planning::NewSurfaceHold hold_;                  // the camera's record less what only the newest predictions have
  std::vector<Eigen::Vector3f> previous_samples_, change_samples_;
  std::vector<perception::SegmentedFrame> coverage_frames_;
  std::uint64_t prediction_id_ = 0, last_frame_ = 0;
  bool frames_seen_ = false;
  std::optional<delivery::CapturePolicy> view_policy_;  // with views_as_delivered
  planning::CellThinner support_thinner_{config_.support_cell};
  std::vector<Eigen::Vector3f> support_points_;  // mapped_points_' newest, one a support_cell
  planning::PointKdTree mapped_tree_;            // support_points_, with uses_support()
  // What the planner reads of coverage_ with imaged_guess_observed.
  planning::ImagedGuessObserved imaged_guess_{&coverage_, &mapped_tree_, config_.support_radius};
  std::vector<std::uint8_t> supported_;  // per target of targets_: a mapped point within the support radius
  GridObstacles obstacles_;
  // For the planner's viewpoints, with reachable_viewpoints_only (its 1.8 MB grid copy otherwise not held).
  std::optional<ReachableWithPrediction> reachable_;
  std::vector<Eigen::Vector3f> given_up_;
  planning::GlobalPath route_;
  platform::LatestValue<planning::GlobalPath> routes_;
  std::uint64_t route_cycle_ = 0;
  // Two-stage.
  enum class Stage { kSurvey, kCover, kDone } stage_two_ = Stage::kSurvey;
  bool survey_planned_ = false;
  RouteProgress progress_;
  std::atomic<std::shared_ptr<const prediction::PublishedPrediction>> offline_model_;
  // Exploration.
  std::optional<FrontierExplorer> explorer_;
  std::vector<double> coverage_history_;
  // Published.
  std::atomic<std::uint64_t> target_voxels_{0}, predictions_{0};
  std::atomic<double> change_m_{0}, coverage_share_{0};
  std::atomic<int> viewpoints_left_{-1};
  std::atomic<bool> on_fallback_{false};
};

}  // namespace flyco::sim_app
