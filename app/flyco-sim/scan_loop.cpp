// SPDX-License-Identifier: Apache-2.0
#include "scan_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flyco/mapping/clearance_export.hpp"
#include "flyco/planning/surface_change.hpp"
#include "flyco/platform/log.hpp"
#include "height_field_model.hpp"

namespace flyco::sim_app {

using platform::Nanos;
using namespace std::chrono_literals;

namespace {
constexpr std::size_t kMaxObservers = 256;
constexpr std::size_t kChangeSamples = 2000;  // samples of each prediction's surface measured against the last one's
// m: the local planner's given_up_radius, for the baselines' goals it gave up.
const float kGivenUpRadius = float(planning::LocalPlannerConfig{}.given_up_radius);
constexpr float kBottomBand = 0.5F;          // m above the prediction's lowest point: faces down there lie on the ground
}  // namespace

ScanLoop::ScanLoop(ScanLoopConfig config, prediction::PredictionLink& link, perception::SegmentedFrameBuffer& frames)
    : config_(std::move(config)),
      frames_(frames),
      obstacle_grids_(config_.obstacle_grid),
      seen_free_(config_.map_free_space ? mapping::SeenFreeGrid(config_.seen_free, config_.map_resolution) : mapping::SeenFreeGrid()),
      onboard_(config_.onboard_predictor),
      client_(config_.client, link, onboard_,
              [this](std::uint64_t id, prediction::PredictionRequest& out) {
                if (snapshot_ == nullptr || snapshot_->points.empty()) return platform::Status::error("no target in the map yet");
                frames_.snapshot(request_frames_);
                spread_frames_.merge_into(request_frames_);
                // The space the map has seen empty, from the snapshot's copy (the occupancy map
                // itself is the mapping thread's).
                std::function<bool(const Eigen::Vector3d&)> is_free;
                if (snapshot_->free_space.anchored())
                  is_free = [grid = &snapshot_->free_space](const Eigen::Vector3d& p) { return grid->is_free(p); };
                const prediction::RequestInputs in{snapshot_->points, request_frames_, snapshot_->observers, 0.0, &config_.text,
                                                   std::move(is_free), id, prediction_now_.count()};
                return builder_.build(in, out);
              }),
      stage_(config_.planner),
      coverage_(config_.coverage),
      hold_(config_.new_surface_hold) {
  if (config_.exploration) explorer_.emplace(*config_.exploration);
  if (config_.reachable_viewpoints_only) reachable_.emplace(config_.obstacle_grid, config_.reachable);
  if (config_.views_as_delivered) view_policy_.emplace(*config_.views_as_delivered);
}

void ScanLoop::after_mapping(const mapping::MappingStage& mapping, const hal::FcTelemetry& t, Nanos now) {
  if (now < next_snapshot_ || !t.valid || !t.position.finite()) return;
  next_snapshot_ = now + 1s;
  const Eigen::Vector3f drone(float(t.position.x), float(t.position.y), float(t.position.z));
  const std::uint64_t version = mapping.targets().version();
  if (version > last_version_) {
    last_version_ = version;
    if (observers_.size() == kMaxObservers) {  // keep every other one: the spread matters, not the count
      for (std::size_t i = 0; i < kMaxObservers / 2; ++i) observers_[i] = observers_[2 * i];
      observers_.resize(kMaxObservers / 2);
    }
    observers_.push_back(drone);
    mapping.targets().export_voxels(voxels_);
    TargetSnapshot& s = snapshots_.back();
    s.points.clear();
    Eigen::AlignedBox3f target;
    for (const auto& v : voxels_) {
      s.points.push_back(v.centre);
      target.extend(v.centre);
    }
    s.observers = observers_;
    if (wants_seen_free(mapping.map())) {
      update_seen_free(mapping.map(), target, drone);
      s.free_space = seen_free_;
    }
    s.version = version;
    snapshots_.publish();
    if (uses_support()) {
      mapped_points_.back() = s.points;
      mapped_points_.publish();
    }
    target_voxels_.store(voxels_.size(), std::memory_order_relaxed);
  }
  topics::ClearanceGrid& grid = obstacle_grids_.back();
  mapping::export_clearance(mapping.map(), mapping.field(), drone, grid);
  obstacle_grids_.publish();
}

bool ScanLoop::wants_seen_free(const mapping::OccupancyMap& map) const {
  if (!config_.map_free_space || config_.two_stage || config_.exploration) return false;  // no requests
  return std::abs(map.resolution() - config_.map_resolution) < 1e-9;  // the grid's cells are whole voxels of it
}

void ScanLoop::update_seen_free(const mapping::OccupancyMap& map, const Eigen::AlignedBox3f& target, const Eigen::Vector3f& drone) {
  if (target.isEmpty()) return;
  if (!seen_free_.anchored()) seen_free_.anchor(target.center());
  // The rays carve free space only so far from the sensor, so only the cells near the drone can
  // have changed since the last second (a cell turns back only on a hit, and hits beyond that
  // reach land on surface that was never all free).
  const float reach = map.config().max_clear_range + 1.0F;
  Eigen::AlignedBox3f region(target.min().array() - config_.seen_free_margin, target.max().array() + config_.seen_free_margin);
  region = region.intersection(Eigen::AlignedBox3f(drone.array() - reach, drone.array() + reach));
  seen_free_.update(map, region);
}

void ScanLoop::prediction_cycle(Nanos now) {
  if (config_.two_stage || config_.exploration) return;  // no prediction (two-stage: the global thread takes the snapshots)
  prediction_now_ = now;
  if (const TargetSnapshot* s = snapshots_.acquire(); s != nullptr) snapshot_ = s;
  client_.step(now, snapshot_ != nullptr ? snapshot_->version : 0);
  on_fallback_.store(client_.stats().on_fallback, std::memory_order_relaxed);
}

void ScanLoop::take_mesh(planning::SurfaceMesh mesh) {
  mesh_ = std::move(mesh);
  bvh_.build(mesh_);
  const float spacing = config_.target_spacing > 0 ? config_.target_spacing : config_.planner.effective_target_spacing();
  targets_ = planning::sample_surface(mesh_, spacing);
  find_supported();
  recheck_views();
  // What completion counts: the surface less its bottom, the faces that close it along the
  // ground and face down. No camera above the ground sees them (with the true shed they were a
  // quarter of the surface, and the measure stopped at 77%). With completion_within_reach, less
  // too what no viewpoint could see.
  float ground = std::numeric_limits<float>::infinity();
  for (const auto& v : mesh_.vertices) ground = std::min(ground, v.z());
  const planning::CameraModel& camera = config_.planner.camera;
  const planning::CameraReach reach{.lowest_camera = config_.planner.viewpoints.min_height,
                                    .max_incidence = camera.max_incidence,
                                    .min_range = camera.min_range,
                                    .max_range = camera.max_range};
  completion_targets_ = {};
  for (std::size_t i = 0; i < targets_.points.size(); ++i) {
    if (targets_.normals[i].z() < -0.5F && targets_.points[i].z() < ground + kBottomBand) continue;
    if (config_.completion_within_reach && !planning::seeable_from_above(targets_.points[i], targets_.normals[i], reach)) continue;
    completion_targets_.points.push_back(targets_.points[i]);
    completion_targets_.normals.push_back(targets_.normals[i]);
    completion_targets_.areas.push_back(targets_.areas[i]);
  }
}

void ScanLoop::find_supported() {
  supported_.clear();  // empty: every target counts
  if (!uses_support()) return;
  const bool fresh = mapped_points_.fresh();
  if (const std::vector<Eigen::Vector3f>* mapped = mapped_points_.acquire(); mapped != nullptr && fresh) {
    support_thinner_.thin(*mapped, support_points_);
    mapped_tree_.build(support_points_);
  }
  mapped_tree_.near_mask(targets_.points, config_.support_radius, supported_);
}

void ScanLoop::recheck_views() {
  if (config_.coverage.view_log > 0) coverage_.recheck(targets_, bvh_, supported_);  // nothing kept: nothing to ask
}

void ScanLoop::take_prediction(const prediction::PublishedPrediction& p) {
  prediction_id_ = p.request_id;
  planning::SurfaceMesh mesh{p.surface.vertices, p.surface.triangles};
  if (platform::Status s = planning::check_mesh(mesh); !s.is_ok()) {
    FLYCO_LOG_WARN("scan", "prediction %llu not planned on: %s", static_cast<unsigned long long>(p.request_id), s.message().c_str());
    return;
  }
  take_mesh(std::move(mesh));
  // How far it moved: samples of each surface against the other's triangles, so that a surface
  // that stayed reads 0 however the two were sampled. A part farther than a viewing distance
  // from the other surface needs viewpoints of its own; it counts as that far.
  planning::thin_samples(targets_.points, kChangeSamples, change_samples_);
  const double change = double(planning::surface_change({&previous_samples_, &previous_bvh_}, {&change_samples_, &bvh_},
                                                        config_.planner.viewpoints.viewing_distance));
  hold_.push(previous_bvh_);
  previous_bvh_ = bvh_;
  previous_samples_.swap(change_samples_);
  change_m_.store(change, std::memory_order_relaxed);
  predictions_.fetch_add(1, std::memory_order_relaxed);
}

void ScanLoop::record_frames() {
  frames_.snapshot(coverage_frames_, frames_seen_ ? std::optional<std::uint64_t>(last_frame_) : std::nullopt);
  for (const auto& f : coverage_frames_) {
    planning::PinholeView view;
    view.world_from_camera = f.view.world_from_camera;
    view.fx = f.view.intrinsics.fx;
    view.fy = f.view.intrinsics.fy;
    view.cx = f.view.intrinsics.cx;
    view.cy = f.view.intrinsics.cy;
    view.width = f.view.intrinsics.width;
    view.height = f.view.intrinsics.height;
    // With views_as_delivered, only the frames the image recorder's rule would keep are views.
    if (!view_policy_ || view_policy_->take(f.view.world_from_camera, delivery::mask_share(f.mask))) {
      if (mesh_.triangles.empty()) coverage_.log_view(view);  // for recheck, once there is a mesh
      else coverage_.add_view(view, targets_, bvh_, marks_allowed());
    }
    if (explorer_) explorer_->see(f.view);
    last_frame_ = std::max(last_frame_, f.frame);
    frames_seen_ = true;
  }
}

void ScanLoop::global_cycle(const planning::Viewpoint& drone, const planning::LocalStageStats& local, Nanos now) {
  const planning::UnreachablePoints& given_up = local.unreachable;
  // The newly given up (those the local planner's ring no longer holds are lost: 32 in a second
  // does not happen).
  for (std::uint64_t k = std::max<std::uint64_t>(given_up_.size(), given_up.first_held()); k < given_up.total; ++k)
    given_up_.push_back(given_up.at(k));
  if (const topics::ClearanceGrid* g = obstacle_grids_.acquire(); g != nullptr) obstacles_.grid = g;
  obstacles_.given_up = &given_up_;
  obstacles_.given_up_clearance = config_.given_up_clearance;
  if (config_.two_stage) return two_stage_cycle(drone, given_up, now);
  if (config_.exploration) return exploration_cycle(drone, given_up, now);

  const auto latest = client_.latest();
  if (latest != nullptr && latest->request_id != prediction_id_) take_prediction(*latest);
  if (reachable_ && obstacles_.grid != nullptr) {
    std::span<const Eigen::Vector3f> predicted;
    if (latest != nullptr) predicted = latest->surface.points;
    reachable_->update(*obstacles_.grid, predicted, drone.position);
    obstacles_.space = &reachable_->space();
  }
  record_frames();
  if (mesh_.triangles.empty()) return;
  record_coverage();
  planning::PlannerInput in;
  in.mesh = &mesh_;
  hold_.set_seen(guesses_observed() ? static_cast<const planning::ObservedSurface*>(&imaged_guess_) : &coverage_);
  in.observed = &hold_;
  in.obstacles = &obstacles_;
  in.drone = drone;
  in.route_end = route_end();
  in.lead_passed = config_.release_passed_lead && passed_lead(local);
  if (platform::Status s = stage_.run_cycle(in, now); !s.is_ok()) {
    FLYCO_LOG_WARN("scan", "global planning cycle failed: %s", s.message().c_str());
    return;
  }
  stage_.output().read(route_);
  routes_.publish(route_);
  viewpoints_left_.store(int(stage_.last_plan().route.order.size()), std::memory_order_relaxed);
}

bool ScanLoop::passed_lead(const planning::LocalStageStats& local) const {
  // The lead is the published route's first viewpoint; the local planner's progress counts the
  // points of the route it follows that it has flown past.
  if (local.route_cycle != route_.cycle) return false;
  for (std::uint32_t k = 0; k < route_.count; ++k)
    if (route_.points[k].viewpoint >= 0) return local.next_point > k;
  return false;
}

void ScanLoop::two_stage_cycle(const planning::Viewpoint& drone, const planning::UnreachablePoints& given_up, Nanos now) {
  const TwoStageConfig& two = *config_.two_stage;
  record_frames();
  if (!mesh_.triangles.empty()) record_coverage();
  if (const TargetSnapshot* s = snapshots_.acquire(); s != nullptr) snapshot_ = s;
  if (stage_two_ == Stage::kSurvey && !survey_planned_) {
    progress_.reset(lawnmower(two.area, drone.position.head<2>(), two.lawnmower));
    survey_planned_ = true;
    FLYCO_LOG_INFO("scan", "two-stage: lawnmower of %zu points over the area", progress_.left());
  }
  progress_.update(drone.position, given_up, kGivenUpRadius);
  if (stage_two_ == Stage::kSurvey && progress_.finished()) {
    // The first pass is flown: an offline plan on the model of what it mapped, flown once.
    stage_two_ = Stage::kDone;
    planning::SurfaceMesh model;
    const platform::Status built = snapshot_ == nullptr ? platform::Status::error("no target voxel in the map")
                                                        : height_field_mesh(snapshot_->points, two.model_cell, model);
    if (!built.is_ok()) {
      FLYCO_LOG_WARN("scan", "two-stage: no model to plan on: %s", built.message().c_str());
    } else {
      take_mesh(std::move(model));
      auto published = std::make_shared<prediction::PublishedPrediction>();
      published->surface.vertices = mesh_.vertices;
      published->surface.triangles = mesh_.triangles;
      published->surface.points = targets_.points;
      offline_model_.store(std::move(published));
      planning::PlannerInput in;
      in.mesh = &mesh_;
      in.obstacles = &obstacles_;
      in.drone = drone;
      in.route_end = route_end();
      if (platform::Status s = stage_.run_cycle(in, now); !s.is_ok()) {
        FLYCO_LOG_WARN("scan", "two-stage: the offline plan failed: %s", s.message().c_str());
      } else {
        stage_.output().read(route_);
        progress_.reset(std::vector<planning::GlobalPathPoint>(route_.points.begin(), route_.points.begin() + route_.count));
        stage_two_ = Stage::kCover;
        FLYCO_LOG_INFO("scan", "two-stage: offline plan of %zu points on a model of %zu triangles from %zu target voxels", progress_.left(),
                       mesh_.triangles.size(), snapshot_->points.size());
      }
    }
  } else if (stage_two_ == Stage::kCover && progress_.finished()) {
    stage_two_ = Stage::kDone;
  }
  if (stage_two_ == Stage::kDone) {
    viewpoints_left_.store(0, std::memory_order_relaxed);
    return;
  }
  progress_.remaining(route_);
  publish_route(now);
  viewpoints_left_.store(int(progress_.left()), std::memory_order_relaxed);
}

void ScanLoop::exploration_cycle(const planning::Viewpoint& drone, const planning::UnreachablePoints& given_up, Nanos now) {
  record_frames();
  if (obstacles_.grid == nullptr) return;  // nothing mapped yet
  explorer_->map(*obstacles_.grid, drone.position);
  const std::size_t left = explorer_->route(drone.position, given_up, kGivenUpRadius, route_);
  viewpoints_left_.store(int(left), std::memory_order_relaxed);
  if (left > 0) publish_route(now);
}

void ScanLoop::record_coverage() {
  const double share = coverage_.covered_share(completion_targets_);
  coverage_share_.store(share, std::memory_order_relaxed);
  coverage_history_.push_back(share);
}

void ScanLoop::publish_route(Nanos now) {
  route_.cycle = ++route_cycle_;
  route_.t_pub = now;
  routes_.publish(route_);
}

ScanFigures ScanLoop::figures() const {
  ScanFigures f;
  f.target_voxels = target_voxels_.load(std::memory_order_relaxed);
  f.predictions = predictions_.load(std::memory_order_relaxed);
  f.prediction_change_m = change_m_.load(std::memory_order_relaxed);
  f.predicted_coverage = coverage_share_.load(std::memory_order_relaxed);
  f.viewpoints_left = viewpoints_left_.load(std::memory_order_relaxed);
  f.on_fallback = on_fallback_.load(std::memory_order_relaxed);
  return f;
}

}  // namespace flyco::sim_app
