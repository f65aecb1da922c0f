// SPDX-License-Identifier: Apache-2.0
#include "delivery_evaluation.hpp"

#include <algorithm>
#include <unordered_map>

#include "flyco/delivery/colmap_model.hpp"
#include "flyco/planning/seeable_surface.hpp"

namespace flyco::sim_app {
namespace {
constexpr std::size_t kMaxTruth = 20000;
// The lowest a camera goes in any method's flight, for what the measure counts as seeable: a
// 4.5 kg drone of 0.55 m radius does not scan with its camera nearer the ground than this (the
// planner's viewpoints stay above 2.5 m). Method-blind: it rules out surface no camera can
// image, not surface one method fails to reach.
constexpr float kLowestCameraM = 1.0F;

// The step that takes at most kMaxTruth of `size` points, evenly spread.
std::size_t stride_for_at_most_max_truth(std::size_t size) { return std::max<std::size_t>(1, (size + kMaxTruth - 1) / kMaxTruth); }

// One point per cell not recalled (the cell's first sample, whose normal says which way it
// faces), every k-th of them so at most kMaxTruth.
MissedSurface missed_cells(const hal::sim::CoverageEvaluator& evaluator) {
  MissedSurface m;
  const std::size_t cells = evaluator.cell_count();
  if (cells == 0) return m;
  std::vector<bool> counted(cells, false);
  std::vector<Eigen::Vector3f> all;
  std::size_t up = 0, side = 0, down = 0, once = 0;
  for (const hal::sim::SurfaceSample& s : evaluator.samples()) {
    if (s.cell >= cells || counted[s.cell] || evaluator.cell_recalled(s.cell)) continue;
    counted[s.cell] = true;
    (s.normal[2] > 0.5F ? up : s.normal[2] < -0.5F ? down : side) += 1;
    once += evaluator.cell_views(s.cell) == 1 ? 1 : 0;
    all.emplace_back(s.position[0], s.position[1], s.position[2]);
  }
  const double n = double(cells);
  m.shares = {double(all.size()) / n, double(up) / n, double(side) / n, double(down) / n, double(once) / n};
  const std::size_t stride = stride_for_at_most_max_truth(all.size());
  for (std::size_t i = 0; i < all.size(); i += stride) m.points.push_back(all[i]);
  return m;
}
}  // namespace

platform::Status load_placed_mesh(const std::string& path, const hal::sim::Placement& placement, hal::sim::TriangleMesh& out) {
  hal::sim::World scratch;  // only its loader and the placement are used
  std::uint32_t id = 0;
  if (auto s = scratch.load_mesh(path, "placed", hal::sim::ObjectRole::kTarget, placement, id); !s) return s;
  out = scratch.object(id)->mesh;
  return platform::Status::ok();
}

hal::sim::CoverageEvaluator TruthSurface::evaluator(const hal::sim::CoverageConfig& config) const {
  hal::sim::CoverageEvaluator e = outer ? hal::sim::CoverageEvaluator(*world, *outer, config) : hal::sim::CoverageEvaluator(*world, target, config);
  const planning::CameraReach reach{.lowest_camera = kLowestCameraM,
                                    .max_incidence = float(config.max_incidence_deg * M_PI / 180.0),
                                    .min_range = float(kContactRadiusM),
                                    .max_range = float(config.max_range)};
  e.restrict_to([&reach](const hal::sim::SurfaceSample& s) {
    const Eigen::Vector3f p(s.position[0], s.position[1], s.position[2]), n(s.normal[0], s.normal[1], s.normal[2]);
    const bool on_ground_facing_down = p.z() < 0.3F && n.z() < -0.5F;  // the measure's rule before the reach's
    return !on_ground_facing_down && planning::seeable_from_above(p, n, reach);
  });
  return e;
}

platform::Status load_truth_surface(const hal::sim::Scene& scene, const hal::sim::World& world, std::uint32_t target, TruthSurface& out) {
  out.world = &world;
  out.target = target;
  out.outer.reset();
  for (const auto& o : scene.objects) {
    if (o.role != hal::sim::ObjectRole::kTarget || o.outer_mesh_path.empty()) continue;
    hal::sim::TriangleMesh mesh;
    if (auto s = load_placed_mesh(o.outer_mesh_path, o.placement, mesh); !s) return s;
    out.outer = std::move(mesh);
  }
  return platform::Status::ok();
}

DeliveryEvaluation evaluate_delivery(const TruthSurface& truth, const std::filesystem::path& dir,
                                     const std::vector<delivery::RecordedImage>& recorded, double camera_range_m) {
  DeliveryEvaluation e;
  hal::sim::CoverageConfig config;
  config.grid = 0.05;
  config.max_range = camera_range_m;
  config.max_incidence_deg = 70.0;
  config.min_views = 2;
  hal::sim::CoverageEvaluator evaluator = truth.evaluator(config);
  e.surface_cells = evaluator.cell_count();
  if (recorded.empty()) {  // nothing kept (the target never in view): an empty delivery, not a broken one
    e.missed = missed_cells(evaluator);
    return e;
  }
  delivery::ColmapModel model;
  e.model = read_colmap_model(dir, model);
  if (!e.model.is_ok()) {
    e.missed = missed_cells(evaluator);
    return e;
  }
  std::unordered_map<std::uint32_t, double> time_of;
  for (const auto& r : recorded) time_of[r.colmap.id] = platform::to_seconds(r.t);
  std::sort(model.images.begin(), model.images.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  hal::CameraIntrinsics K = model.camera;
  for (const delivery::ColmapImage& image : model.images) {
    hal::sim::SensorPose pose;
    const Eigen::Vector3d c = image.world_from_camera.translation();
    pose.position = {c.x(), c.y(), c.z()};
    const Eigen::Matrix3d R = image.world_from_camera.linear();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) pose.rotation[3 * r + k] = R(r, k);
    evaluator.observe(pose, K);
    const auto t = time_of.find(image.id);
    e.curve.push_back({t != time_of.end() ? t->second : double(e.curve.size()), evaluator.grid_completeness()});
  }
  e.images = model.images.size();
  e.completeness = evaluator.grid_completeness();
  e.missed = missed_cells(evaluator);
  return e;
}

std::vector<Eigen::Vector3f> truth_points_for_scoring(const TruthSurface& truth) {
  hal::sim::CoverageConfig config;
  config.grid = 0.2;
  const hal::sim::CoverageEvaluator surface = truth.evaluator(config);
  const std::size_t stride = stride_for_at_most_max_truth(surface.samples().size());
  std::vector<Eigen::Vector3f> points;
  points.reserve(surface.samples().size() / stride + 1);
  for (std::size_t i = 0; i < surface.samples().size(); i += stride) {
    const auto& s = surface.samples()[i];
    points.emplace_back(s.position[0], s.position[1], s.position[2]);
  }
  return points;
}

}  // namespace flyco::sim_app
