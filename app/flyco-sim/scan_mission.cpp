// SPDX-License-Identifier: Apache-2.0
#include "scan_mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "flyco/delivery/image_recorder.hpp"
#include "flyco/delivery/point_cloud_ply.hpp"
#include "flyco/hal/sim/coverage_evaluator.hpp"
#include "flyco/mapping/mission_octree.hpp"
#include "flyco/mapping/unseen_obstacles.hpp"
#include "flyco/mission/mission_prompt.hpp"
#include "flyco/platform/log.hpp"
#include "delivery_evaluation.hpp"
#include "prediction_scorer.hpp"
#include "lockstep_stack.hpp"
#include "mission_report.hpp"
#include "coverage_targets_record.hpp"
#include "route_record.hpp"
#include "route_targets_record.hpp"
#include "scan_report.hpp"
#include "scene_seed.hpp"
#include "truth_predictor.hpp"
#include "planner_camera.hpp"
#include "scene_setup.hpp"
#include "mission_runner.hpp"
#include "scan_loop.hpp"
#include "sim_ground_link.hpp"

namespace flyco::sim_app {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// m above the take-off point: the return climbs to it, then flies home (MissionRunner).
constexpr double kReturnHeight = 6.0;
// The ground station's time per prediction, the middle of the paper's 562-689 ms.
constexpr platform::Nanos kGroundPredictionTime = 600ms;
// The global planner's time per cycle on the drone computer, the paper's for the red-brick
// building (its real-world computation table: 309 ms; 235-458 ms over its four missions). Only
// the synchronous ablation waits for it (see there).
constexpr platform::Nanos kGlobalPlanningTime = 309ms;
// Longer than any kick-bounded search takes: the bound that never ends one.
constexpr std::chrono::nanoseconds kUnboundedAtspTime = std::chrono::seconds(10);
// Views the record keeps for --recheck-views: a 900 s scan's images (every frame: its last ~450 s).
constexpr std::size_t kRecheckViews = 4096;

platform::Nanos seconds(double s) { return std::chrono::duration_cast<platform::Nanos>(std::chrono::duration<double>(s)); }

// Installs a logger on the stack's clock for its lifetime and drains it into a file.
class MissionLog {
 public:
  MissionLog(const platform::Clock& clock, const fs::path& path) : logger_(clock), file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) std::fprintf(stderr, "flyco-sim: cannot write %s; logging to stderr\n", path.c_str());
    platform::install_logger(&logger_);
    writer_ = std::thread([this] { platform::run_log_writer(logger_, stop_, file_ != nullptr ? file_ : stderr, 100ms); });
  }
  ~MissionLog() {
    stop_ = true;
    writer_.join();
    platform::install_logger(nullptr);
    if (file_ != nullptr) std::fclose(file_);
  }
  MissionLog(const MissionLog&) = delete;
  MissionLog& operator=(const MissionLog&) = delete;
  std::uint64_t dropped() const { return logger_.dropped(); }

 private:
  platform::Logger logger_;
  std::FILE* file_;
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

std::string object_name(const hal::sim::World& world, std::uint32_t id) {
  for (const auto& o : world.objects())
    if (o.id == id) return o.name;
  return "object " + std::to_string(id);
}

void write_refusal(const fs::path& out, const hal::sim::Scene& scene, const std::string& why) {
  std::ofstream report(out / "report.json");
  report << "{\n  \"scene\": " << json_string(scene.name) << ",\n  \"flight\": \"scan mission\",\n  \"result\": \"prompt refused\",\n"
         << "  \"failure\": " << json_string(why) << "\n}\n";
}

// The first viewpoint of the newest route at or after the local planner's next point (when
// the planner has moved on to a newer route than `stats` knew, its first viewpoint); null when
// no route or none is left. Reads the route into `route`.
const planning::GlobalPathPoint* next_viewpoint(const platform::LatestValue<planning::GlobalPath>& routes,
                                                const planning::LocalStageStats& stats, planning::GlobalPath& route) {
  if (!routes.read(route)) {
    route.cycle = 0;
    return nullptr;
  }
  const std::uint32_t from = stats.route_cycle == route.cycle ? stats.next_point : 0;
  for (std::uint32_t i = from; i < route.count; ++i)
    if (route.points[i].viewpoint >= 0) return &route.points[i];
  return nullptr;
}

}  // namespace

int run_scan_mission(const hal::sim::Scene& scene_as_written, const hal::sim::World& world, std::uint32_t target,
                     const ScanMissionOptions& opt) {
  const fs::path out(opt.out);
  if (platform::Status s = mission::validate(opt.mission); !s.is_ok()) {
    std::fprintf(stderr, "flyco-sim: %s\n", s.message().c_str());
    return 2;
  }
  hal::sim::Scene scene = seeded_scene(scene_as_written, world, opt.seed);
  if (opt.lidar_mount) scene.lidar_mount = *opt.lidar_mount;
  // Both predictors judge "the sensor looked there and saw nothing" with the mounted band.
  const hal::ElevationBand lidar_band = hal::body_elevation_band(scene.lidar_mount);
  prediction::GeometricPredictorConfig predictor_config;
  predictor_config.observer_min_elevation_deg = lidar_band.min_deg;
  predictor_config.observer_max_elevation_deg = lidar_band.max_deg;
  predictor_config.depth_by_consensus = opt.depth_consensus;
  if (opt.rise_persistence) predictor_config.rise_persistence = *opt.rise_persistence;
  if (opt.min_opening_m) predictor_config.planning_min_opening = *opt.min_opening_m;
  LockstepStack stack(world, simulator_config(scene));
  if (opt.seed != 0) {
    // The user draws the box on the first frame the drone sends from where it stands.
    hal::sim::RenderedImage first;
    stack.sim().render({.colour = false, .object_ids = true}, first);
    if (const auto box = seeded_box(first, target, opt.seed)) {
      scene.prompt.box = *box;
      scene.prompt.clicks.clear();
    }
  }
  if (opt.box) {
    scene.prompt.box = *opt.box;
    scene.prompt.clicks.clear();
  }
  const mission::MissionPrompt prompt = mission_prompt(scene.prompt);
  if (platform::Status s = mission::check_prompt(prompt, scene.camera.width, scene.camera.height); !s.is_ok()) {
    std::fprintf(stderr, "flyco-sim: %s; not taking off\n", s.message().c_str());
    write_refusal(out, scene, s.message());
    return 2;
  }

  // The mission log (delivered with the data): every stage's records, stamped with simulated
  // time, written by a thread of its own so no stage waits for the file.
  MissionLog log(stack.clock(), out / "mission.log");
  stack.enable_mapping({});
  perception::SimSegmenterConfig segmenter = segmenter_config(scene, world);
  if (opt.two_stage) {
    // The baseline's target is picked by ground truth (standing in for the manual
    // segmentation of its first pass's map): the simulated model without its failures.
    segmenter.boundary_noise = segmenter.leakage = segmenter.drift = segmenter.collapse = false;
  }
  stack.enable_perception(segmenter, {}, perception_prompt(prompt));
  perception::SegmentedFrameBuffer& frames = stack.perception()->frames();

  // The ground station: its own predictor, behind the simulated link; for the benchmark's
  // upper bound, the true surface instead.
  prediction::GeometricPredictor geometric(predictor_config);
  std::unique_ptr<TruthPredictor> truth;
  if (!opt.true_mesh.empty()) {
    const hal::sim::SceneObject* t = nullptr;
    for (const auto& o : scene.objects)
      if (o.role == hal::sim::ObjectRole::kTarget) t = &o;
    if (t == nullptr) {
      std::fprintf(stderr, "flyco-sim: --true-mesh: the scene has no target object\n");
      return 2;
    }
    if (auto s = TruthPredictor::load(opt.true_mesh, t->placement, truth); !s) {
      std::fprintf(stderr, "flyco-sim: --true-mesh: %s\n", s.message().c_str());
      return 2;
    }
  }
  prediction::Predictor& ground_predictor = truth ? static_cast<prediction::Predictor&>(*truth) : geometric;
  // Lockstep charges every compute step a fixed time; the ground's prediction gets the paper's
  // (562-689 ms, prediction plus densification, in its latency table) rather than this host's
  // load-dependent one, so that a seed flies the same run on any machine.
  SimGroundLink link(stack.clock(), ground_predictor, 300ms, kGroundPredictionTime);
  for (const auto& [from, to] : opt.link_outages) link.add_outage(seconds(from), seconds(to));
  if (opt.onboard_only) link.add_outage(0ns, seconds(1e9));
  if (!opt.record_requests.empty()) {
    std::error_code made;
    std::filesystem::create_directories(opt.record_requests, made);
    if (made || !std::filesystem::is_directory(opt.record_requests)) {
      std::fprintf(stderr, "flyco-sim: --record-requests: cannot make the folder %s%s%s\n", opt.record_requests.c_str(),
                   made ? ": " : "", made ? made.message().c_str() : "");
      return 2;
    }
    link.record_requests(opt.record_requests);
  }
  ScanLoopConfig scan_config;
  scan_config.text = prompt.text;
  scan_config.map_resolution = stack.mapping()->map().resolution();
  scan_config.map_free_space = opt.map_free_space;
  scan_config.onboard_predictor = predictor_config;
  scan_config.planner.camera = planner_camera(scene.camera, scan_config.planner.camera);
  scan_config.planner.consistency = opt.consistency;
  if (opt.matched_groups) scan_config.planner.matched_groups = std::size_t(*opt.matched_groups);
  if (opt.match_radius_m) scan_config.planner.match_radius = float(*opt.match_radius_m);
  if (opt.normal_radius_m) scan_config.planner.target_normal_radius = float(*opt.normal_radius_m);
  scan_config.planner.viewpoints.min_new_targets = std::size_t(opt.min_new_targets.value_or(kMinNewTargets));
  scan_config.coverage.planner_reach = opt.observed_reach_cells;
  scan_config.coverage.planner_views = opt.planner_views;
  if (opt.own_cell_marks) scan_config.coverage.planner_reach = scan_config.coverage.completion_reach = 0;
  if (opt.recheck_views) scan_config.coverage.view_log = kRecheckViews;
  if (opt.recheck_support_m) {
    scan_config.support_radius = float(*opt.recheck_support_m);
  } else {
    scan_config.support_radius = float(opt.mark_support_m.value_or(kSupportRadiusM));
    scan_config.support_marks = scan_config.support_radius > 0;
  }
  scan_config.support_cell = float(opt.support_cell_m.value_or(kSupportCellM));
  scan_config.imaged_guess_observed = opt.imaged_guess_observed;
  scan_config.completion_within_reach = opt.completion_within_reach;
  if (opt.delivered_views) scan_config.views_as_delivered = delivery::RecorderConfig{}.capture;  // the recorder's below
  scan_config.new_surface_hold.predictions = opt.new_surface_predictions;
  scan_config.new_surface_hold.tolerance = float(opt.new_surface_tolerance_m);
  scan_config.release_passed_lead = !opt.viewpoints_fixed;
  scan_config.route_end = Eigen::Vector3f(0.0F, 0.0F, float(kReturnHeight));  // the runner's way home ends there
  // The route's ATSP searches end on their kick bounds, not on the solver's 20 ms wall-clock
  // guard: how far a search got in 20 ms of this host's time would make the route depend on
  // the host's load (lockstep charges the planner a fixed time whatever it took).
  for (planning::AtspOptions* atsp : {&scan_config.planner.route.group_order, &scan_config.planner.route.within_group,
                                      &scan_config.planner.route.refine})
    atsp->time_limit = kUnboundedAtspTime;
  // The baselines' areas come from the target's true extent (standing in for the user's).
  Eigen::AlignedBox3f target_extent;
  for (const auto& o : world.objects())
    if (o.id == target)
      for (const auto& v : o.mesh.vertices) target_extent.extend(Eigen::Vector3f(v[0], v[1], v[2]));
  if (opt.two_stage) {
    const float margin = float(opt.two_stage_margin_m);
    LawnmowerConfig survey;
    // Upright, the Mid-360 sees the walls from below at 5 m; inverted it looks down, so the
    // pass flies over the top (the true height stands in for the user's box, as the area does).
    if (scene.lidar_mount == hal::LidarMount::kInverted) survey.height = target_extent.max().z() + 5.0F;
    scan_config.two_stage = TwoStageConfig{
        Eigen::AlignedBox2f(target_extent.min().head<2>().array() - margin, target_extent.max().head<2>().array() + margin), survey, 0.5F};
    scan_config.planner.consistency = false;  // one plan, nothing to be consistent with
  }
  if (opt.explore_box != 0) {
    const float around = opt.explore_box == 1 ? 5.0F : 15.0F, up = opt.explore_box == 1 ? 5.0F : 10.0F;
    ExplorationConfig e;
    e.box = Eigen::AlignedBox3f(Eigen::Vector3f(target_extent.min().x() - around, target_extent.min().y() - around, 0.0F),
                                Eigen::Vector3f(target_extent.max().x() + around, target_extent.max().y() + around, target_extent.max().z() + up));
    scan_config.exploration = e;
  }
  // Among the scene's trees and walls the trajectory keeps the drone radius plus what tracking
  // and gusts take (control error up to 0.3 m in the HIL flights): 0.55 m alone let a wall
  // flight touch.
  planning::LocalStageConfig local;
  local.planner.limits.clearance = 0.85;
  local.planner.astar.safe_radius = std::max(local.planner.astar.safe_radius, 1.0F);
  local.planner.viewpoints_fixed = opt.viewpoints_fixed;
  // The camera, not the body origin, is what goes through each viewpoint (the gimbal hangs
  // 0.29 m off it); safe with the inverted LiDAR's blind ceiling below, not without it.
  local.camera_in_body = stack.camera_offset();
  // The global planner rules out viewpoints no path of the local planner's A* could get to.
  scan_config.reachable_viewpoints_only = opt.reachable_viewpoints_only;
  scan_config.reachable.safe_radius = local.planner.astar.safe_radius;
  scan_config.reachable.min_radius = local.planner.astar.min_radius;
  scan_config.reachable.escape_distance = local.planner.astar.escape_distance;
  ScanLoop scan(scan_config, link, frames);
  MissionRunner runner(opt.mission, stack.fc(), scan, kReturnHeight);
  stack.enable_local_flight(local, {}, runner.routes());
  // Where the LiDAR has not looked (a roof under the drone: upright, the Mid-360 sees nothing
  // below -7 degrees), the newest prediction stands in as an obstacle for the local planner; with
  // --blind-floor, so does a floor under what some scan saw free over the predicted structure.
  // A LiDAR that cannot look up (inverted: nothing above +7 degrees) gets the mirror, a ceiling
  // of unseen space beside the walls the map has: fire station seed 3 climbed along the west
  // wall under the upper storey's unseen 0.8 m overhang and touched it.
  mapping::UnseenObstacles unseen({.lower_fov_deg = float(-lidar_band.min_deg), .upper_fov_deg = float(lidar_band.max_deg)});
  const bool blind_ceiling = lidar_band.max_deg < 20.0;
  ScanReport::UnseenTally unseen_tally;  // mapping thread's; read for the report once it has stopped
  stack.local_flight()->set_after_export([&](topics::ClearanceGrid& grid, const Eigen::Vector3f& drone) {
    unseen.begin(grid);
    if (const auto p = scan.prediction(); p != nullptr) {
      unseen.add_predicted(p->surface.points, grid);
      Eigen::AlignedBox3f predicted;
      if (blind_ceiling || opt.blind_floor)
        for (const Eigen::Vector3f& q : p->surface.points) predicted.extend(q);
      // Over the predicted structure and below its top, widened by what it may fall short by:
      // 1 m, and for the ceiling an overhang's reach beyond the walls it was predicted from.
      const auto widened = [&](float by) {
        return Eigen::AlignedBox2f(predicted.min().head<2>().array() - by, predicted.max().head<2>().array() + by);
      };
      if (blind_ceiling && !predicted.isEmpty())
        unseen.add_blind_ceiling(drone, widened(2.0F), predicted.max().z() + 1.0F, grid);
      if (opt.blind_floor && !predicted.isEmpty())
        unseen.add_blind_floor(drone, widened(1.0F), predicted.max().z() + 1.0F, grid);
    } else if (blind_ceiling && scan_config.exploration) {
      // The exploration baselines have no prediction: the ceiling stands over their box instead
      // (explore Z1, fire station seed 2, climbed the north wall under the upper storey's
      // overhang and touched it at 626 s).
      const Eigen::AlignedBox3f& box = scan_config.exploration->box;
      unseen.add_blind_ceiling(drone, Eigen::AlignedBox2f(box.min().head<2>(), box.max().head<2>()), box.max().z(), grid);
    }
    unseen.lower(grid);
    unseen_tally.add(unseen.last().predicted_seeds, unseen.last().floor_seeds, unseen.last().ceiling_seeds);
  });
  runner.attach(
      *stack.local_flight(), [&stack] { return stack.packets(); }, [&stack] { return stack.perception()->camera_frames(); });

  mapping::MissionOctree octree(stack.mapping()->map().resolution());
  stack.set_before_recenter([&](mapping::OccupancyMap& map) { octree.absorb(map); });
  stack.set_after_mapping([&](const mapping::MappingStage& m, platform::Nanos now) { scan.after_mapping(m, stack.fc().telemetry(), now); });
  // The delivered images: keyframes of the target written by the storage thread as they are
  // kept, with the COLMAP model beside them.
  delivery::ImageRecorder recorder({}, out);
  if (platform::Status s = recorder.open(); !s.is_ok()) {
    std::fprintf(stderr, "flyco-sim: %s\n", s.message().c_str());
    return 2;
  }
  LatencyRecord global_latency(std::size_t(opt.max_time_s) + 16), local_latency(std::size_t(20 * opt.max_time_s) + 64);
  stack.record_local_latency(&local_latency);
  RouteRecord route_record(std::size_t(opt.max_time_s) + 16);
  RouteTargetsRecord route_targets;
  if (opt.record_route_targets) {
    if (platform::Status s = route_targets.open(out / "route_targets.csv"); !s.is_ok()) {
      std::fprintf(stderr, "flyco-sim: --record-route-targets: %s\n", s.message().c_str());
      return 2;
    }
  }
  stack.add_loop("prediction", 100ms, 100ms, [&](platform::Nanos now) { scan.prediction_cycle(now); });
  const auto global_cycle = [&](platform::Nanos now) {
    const hal::FcTelemetry t = stack.fc().telemetry();
    if (!t.valid || t.state != hal::FlightState::kInAir) return;
    const hal::GimbalAttitude g = stack.gimbal().attitude();
    planning::Viewpoint drone;
    drone.position = Eigen::Vector3f(float(t.position.x), float(t.position.y), float(t.position.z));
    drone.pitch = g.valid ? float(g.pitch) : 0.0F;
    drone.yaw = float(hal::yaw_of(t.attitude) + (g.valid ? g.yaw : 0.0));
    const planning::LocalStageStats local_stats = stack.local_flight()->planner().published_stats().latest();
    // A cycle that planned (the two-stage and exploration methods seldom do) goes on record.
    const auto planned = [&] { return scan.stage().stats().cycles - scan.stage().stats().failures; };
    const std::uint64_t planned_before = planned();
    global_latency.time(now, [&] { scan.global_cycle(drone, local_stats, now); });
    if (planned() != planned_before) {
      route_record.add(now, scan.stage().last_plan(), drone.position);
      route_targets.add(now, scan.stage());
    }
  };
  if (opt.synchronous) {
    // The paper's ablation of the asynchronous framework: the local planner waits for each
    // global cycle (run on its thread, once a second) before it plans again. Lockstep charges
    // each cycle a fixed 50 us whatever it computed, so the wait is the Orin's planning time,
    // slept on the lockstep clock: the trajectory in use is not replanned for that long, which
    // is what the paper's serial scheme costs (its response latency rose from ~30 ms to
    // 200-300 ms). Without it, this ablation flew as the asynchronous stack did.
    platform::Nanos next_global{0};
    stack.set_before_local_cycle([&, next_global](platform::Nanos now) mutable {
      if (now < next_global) return;
      next_global = now + 1s;
      global_cycle(now);
      stack.clock().sleep_until(now + kGlobalPlanningTime);
    });
  } else {
    stack.add_loop("global", 1s, 1s, global_cycle);
  }
  stack.add_loop("mission", 100ms, 20ms, [&](platform::Nanos now) { runner.step(now); });
  stack.add_loop("storage", 200ms, 200ms, [&](platform::Nanos) { recorder.step(frames); });

  // Evaluation, outside the onboard stack: what the camera has seen (live, for the progress
  // line), and how much of the true surface each prediction reaches.
  // The live measure samples at 0.1 m (a quarter of the samples of the delivery's 0.05 m grid):
  // it runs at 2 Hz on the thread that drives the lockstep clock.
  TruthSurface truth_surface;
  if (auto s = load_truth_surface(scene, world, target, truth_surface); !s) {
    std::fprintf(stderr, "flyco-sim: the target's outer mesh: %s\n", s.message().c_str());
    return 2;
  }
  hal::sim::CoverageEvaluator coverage = truth_surface.evaluator({.grid = 0.1, .max_range = scan_config.coverage.max_range});
  const PredictionScorer scorer(truth_points_for_scoring(truth_surface));
  std::vector<TimedValue> predicted_curve;
  std::uint64_t scored_prediction = 0;
  platform::Nanos next_score{0};  // predictions are scored at most every 5 s

  std::printf("flyco-sim: scene '%s' (%zu objects), prompt \"%s\"; ground station %s\n", scene.name.c_str(), scene.objects.size(),
              prompt.text.c_str(), opt.onboard_only ? "off (onboard predictor only)" : "on the simulated link");
  write_first_frame(stack, scene, out / "first_frame.png");
  if (!runner.start(0ns)) return 1;
  if (auto s = stack.start([](platform::Nanos) {}); !s) {
    std::fprintf(stderr, "flyco-sim: %s\n", s.message().c_str());
    return 1;
  }
  const auto wall_start = std::chrono::steady_clock::now();
  platform::Nanos next_view{0}, next_line{0};
  std::ofstream timeline(out / "timeline.csv");
  timeline << kTimelineHeader << "\n";
  planning::GlobalPath flown_route;  // the route the local planner flies, read for the timeline
  // Closest approach to any object while airborne, searched out to kClearanceSearch (further
  // reads as that); NaN while it never flew.
  double min_clearance = std::nan("");
  std::vector<double> prediction_changes;  // one per prediction the scan loop took
  std::uint64_t predictions_seen = 0;
  const platform::Nanos end = stack.run_until(
      [&] {
        const platform::Nanos now = stack.clock().now();
        const hal::sim::VehicleState& v = stack.sim().vehicle();
        if (v.flight == hal::FlightState::kInAir) min_clearance = std::fmin(min_clearance, world.clearance(v.position, kClearanceSearch));
        if (now >= next_view) {  // the timeline at 2 Hz
          const ScanFigures f = scan.figures();
          if (f.predictions != predictions_seen && std::isfinite(f.prediction_change_m)) prediction_changes.push_back(f.prediction_change_m);
          predictions_seen = f.predictions;
          if (v.flight == hal::FlightState::kInAir) coverage.observe(stack.sim().camera_pose(), stack.sim().camera_intrinsics());
          if (const auto p = scan.prediction(); p != nullptr && p->request_id != scored_prediction && now >= next_score) {
            scored_prediction = p->request_id;
            next_score = now + 5s;
            predicted_curve.push_back({platform::to_seconds(now), scorer.score({p->surface.vertices, p->surface.triangles})});
          }
          timeline << platform::to_seconds(now) << "," << mission::to_string(runner.state()) << "," << v.position.x << "," << v.position.y << ","
                   << v.position.z << "," << std::hypot(v.velocity.x, v.velocity.y, v.velocity.z) << "," << coverage.completeness()
                   << "," << f.predicted_coverage << "," << f.predictions << "," << f.viewpoints_left << "," << recorder.kept();
          // Where the local planner is headed: the first viewpoint of its route it has not passed.
          const planning::LocalStageStats local_stats = stack.local_flight()->planner().published_stats().latest();
          const planning::GlobalPathPoint* next = next_viewpoint(runner.routes(), local_stats, flown_route);
          if (next != nullptr) timeline << "," << flown_route.cycle << "," << next->x << "," << next->y << "," << next->z;
          else timeline << "," << flown_route.cycle << ",,,";
          // How far (m) the newest predicted surface moved from the one before (planning::surface_change).
          if (std::isfinite(f.prediction_change_m)) timeline << "," << f.prediction_change_m;
          else timeline << ",";
          // The local planner's running counts, to tell a slow leg's replans from its failures.
          timeline << "," << local_stats.plans << "," << local_stats.failures << "," << local_stats.held << "," << local_stats.brakes;
          // The newest plan's average speed along its points, its viewpoints, and the limit that
          // binds it (time ratio near 1) or none (well below 1): why a leg is slow.
          timeline << "," << (local_stats.plan_seconds > 0 ? local_stats.plan_metres / local_stats.plan_seconds : 0.0) << ","
                   << local_stats.plan_viewpoints << "," << local_stats.plan_time_ratio << "," << local_stats.plan_binding << "\n";
          next_view = now + 500ms;
        }
        if (now >= next_line) {
          const ScanFigures f = scan.figures();
          std::printf("\r  t=%6.1f s  %-15s  camera has seen %5.1f %% (onboard estimate %5.1f %%)  images %4llu  predictions %3llu%s  viewpoints left %3d   ",
                      platform::to_seconds(now), mission::to_string(runner.state()), 100 * coverage.completeness(), 100 * f.predicted_coverage,
                      static_cast<unsigned long long>(recorder.kept()), static_cast<unsigned long long>(f.predictions),
                      f.on_fallback ? " (onboard)" : "", f.viewpoints_left);
          std::fflush(stdout);
          next_line = now + 1s;
        }
        const mission::MissionState s = runner.state();
        return s == mission::MissionState::kDelivering || s == mission::MissionState::kDone || v.collided;
      },
      seconds(opt.max_time_s));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  stack.stop();
  recorder.close();
  timeline.close();
  std::printf("\n");

  // Delivery: the map, the target cloud, the images' model (already on storage), the report.
  const mapping::MappingStage& mapped = *stack.mapping();
  std::vector<std::string> problems;
  const auto note = [&](const platform::Status& s) {
    if (!s.is_ok()) problems.push_back(s.message());
    return s.is_ok();
  };
  note(write_mission_map(stack, octree, out / "map"));
  note(write_target_cloud(mapped.targets(), out / "target.ply"));
  // The last predicted surface, to compare with the truth and with target.ply offline.
  if (const auto last = scan.prediction(); last != nullptr) note(delivery::write_point_cloud_ply(out / "prediction.ply", last->surface.points));
  note(route_record.write_csv(out / "routes.csv"));
  note(route_targets.close());
  if (opt.record_coverage) note(write_coverage_targets(out / "coverage_targets.csv", scan.completion_targets(), scan.coverage()));
  const DeliveryEvaluation delivered = evaluate_delivery(truth_surface, out, recorder.images(), scan_config.coverage.max_range);
  note(delivered.model);
  PlotInputs plots;
  plots.timeline_csv = out / "timeline.csv";
  plots.target_points = scorer.truth();
  plots.missed_points = delivered.missed.points;
  plots.observed = delivered.curve;
  if (!plots.observed.empty()) plots.observed.push_back({platform::to_seconds(end), delivered.completeness});  // flat to the end of the flight
  plots.predicted = predicted_curve;
  plots.global_ms = &global_latency.samples();
  plots.local_ms = &local_latency.samples();
  note(write_plots(out, plots));
  mission::MissionStateMachine& machine = runner.machine();
  machine.delivery_finished(end, problems.empty());
  for (const std::string& p : problems) std::fprintf(stderr, "flyco-sim: delivery: %s\n", p.c_str());

  const auto& v = stack.sim().vehicle();
  const bool landed = machine.state() == mission::MissionState::kDone && machine.outcome() != mission::Reason::kNone && !v.collided &&
                      v.flight == hal::FlightState::kOnGround;
  const double flight_s = runner.landed_time().count() > 0 ? platform::to_seconds(runner.landed_time() - runner.take_off_time()) : platform::to_seconds(end);
  const bool success = landed && flight_s <= 1500.0 && !(min_clearance < kContactRadiusM);  // the paper's success
  ScanReport r;
  r.unseen = unseen_tally;
  r.scene = scene.name;
  r.seed = opt.seed;
  r.method = opt.method_name();
  r.result = v.collided ? "collision" : landed ? "landed" : "did not land";
  r.outcome = mission::to_string(machine.outcome());
  r.success = success;
  r.flight_s = flight_s;
  r.simulated_s = platform::to_seconds(end);
  r.wall_s = wall_s;
  r.completeness = delivered.completeness;
  r.surface_cells = delivered.surface_cells;
  r.missed = delivered.missed.shares;
  r.images = delivered.images;
  r.image_bytes = recorder.stats().bytes;
  r.camera_seen = coverage.completeness();
  r.onboard_estimate = scan.figures().predicted_coverage;
  r.final_prediction = predicted_curve.empty() ? 0.0 : predicted_curve.back().value;
  r.min_clearance = min_clearance;
  if (!prediction_changes.empty()) {
    std::nth_element(prediction_changes.begin(), prediction_changes.begin() + std::ptrdiff_t(prediction_changes.size() / 2), prediction_changes.end());
    r.prediction_change_m = prediction_changes[prediction_changes.size() / 2];
  }
  r.collided_with = v.collided ? object_name(world, v.collided_with) : "";
  r.battery = v.battery;
  r.delivery_problems = problems;
  r.leads = route_record.lead_counts();
  write_scan_report(out, r, scan, stack, link, machine);
  std::printf("flyco-sim: %s (%s) after %.1f s of flight, %.1f s simulated in %.1f s; completeness %.1f %% (%zu images), closest approach %.2f m\n",
              r.result.c_str(), r.outcome.c_str(), flight_s, platform::to_seconds(end), wall_s, 100 * delivered.completeness, delivered.images, min_clearance);
  std::printf("flyco-sim: delivery in %s/: images/ + COLMAP model, target.ply, prediction.ply, map.bt, mission.log, report.json, report.md, plots/%s\n",
              opt.out.c_str(), problems.empty() ? "" : " (INCOMPLETE, see above)");
  return landed && problems.empty() ? 0 : 1;
}

}  // namespace flyco::sim_app
