// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/global_planner.hpp"

#include <algorithm>
#include <limits>

#include "flyco/planning/smoothed_normals.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::planning {
namespace {

double elapsed_ms(platform::Nanos since) {
  return double((platform::cpu_stopwatch_now() - since).count()) * 1e-6;
}

}  // namespace

float chamfer_distance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  return 0.5F * (unidirectional_chamfer(a, b) + unidirectional_chamfer(b, a));
}

float mean_edge_length(const SurfaceMesh& mesh) {
  double sum = 0;
  std::size_t count = 0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      sum += double((mesh.vertices[t[std::size_t(k)]] - mesh.vertices[t[std::size_t((k + 1) % 3)]]).norm());
      ++count;
    }
  return count > 0 ? float(sum / double(count)) : 0.0F;
}

GlobalPlanner::GlobalPlanner(GlobalPlannerConfig config)
    : config_(config), pool_(std::make_unique<platform::WorkerPool>(config.workers)), missed_(config.missed) {}

platform::Status GlobalPlanner::plan(const PlannerInput& input, GlobalPlan& out) {
  out = {};
  const platform::Nanos t0 = platform::cpu_stopwatch_now();
  if (input.mesh == nullptr) return platform::Status::error("global planner: no mesh");
  if (!input.drone.position.allFinite() || !std::isfinite(input.drone.pitch) || !std::isfinite(input.drone.yaw))
    return platform::Status::error("global planner: drone pose is not finite");
  const SurfaceMesh& mesh = *input.mesh;
  if (auto status = check_mesh(mesh); !status.is_ok()) return platform::Status::error("global planner: " + status.message());
  const std::vector<Eigen::Vector3f> normals = vertex_normals(mesh);
  TriangleBvh bvh;
  bvh.build(mesh);
  CoverageTargets targets = sample_surface(mesh, config_.effective_target_spacing());
  smooth_target_normals(targets, config_.target_normal_radius);
  const float mean_edge = mean_edge_length(mesh);
  out.stats.prepare_ms = elapsed_ms(t0);

  platform::Nanos t = platform::cpu_stopwatch_now();
  InlierSet inliers;
  if (auto status = inliers.build(mesh, normals, bvh, config_.inliers); !status.is_ok())
    return platform::Status::error("global planner: " + status.message());
  out.stats.inliers = inliers.stats();
  out.stats.inliers_ms = elapsed_ms(t);

  t = platform::cpu_stopwatch_now();
  if (const Viewpoint* first = last_first(); first != nullptr && (first->position - input.drone.position).norm() < config_.lead_release_radius)
    out.stats.missed = missed_.count_misses(*first, config_.camera, targets, bvh, input.observed);
  out.stats.written_off_cells = missed_.written_off_cells();
  const SeenOrWrittenOff observed(input.observed, &missed_, config_.camera);
  CoverageProblem problem;
  problem.bvh = &bvh;
  problem.inliers = &inliers;
  problem.targets = &targets;
  problem.observed = &observed;
  problem.obstacles = input.obstacles;
  problem.camera = config_.camera;
  const bool with_history = config_.consistency && history_.valid;
  PreviousViewpoints previous;
  bool reached_lead = false;
  if (with_history) {
    previous = history_.viewpoints;
    previous.sigma = std::max(history_.mean_edge, mean_edge);
    const auto lead = std::size_t(previous.lead);
    reached_lead = previous.lead >= 0 && lead < previous.viewpoints.size() &&
                   ((previous.viewpoints[lead].position - input.drone.position).norm() < config_.lead_release_radius || input.lead_passed);
    if (reached_lead) previous.lead = -1;
  }
  ViewpointSet set = generate_viewpoints(problem, config_.viewpoints, with_history ? &previous : nullptr);
  out.stats.viewpoints_ms = elapsed_ms(t);
  out.stats.surface_targets = targets.points.size();
  out.stats.targets = set.targets;
  out.stats.coverable = set.coverable;
  out.stats.unreachable = set.unreachable;
  out.stats.reused = std::size_t(std::count(set.reused.begin(), set.reused.end(), 1));

  t = platform::cpu_stopwatch_now();
  const auto pieces = skeleton_pieces(inliers.points(), bvh, config_.route.group_radius);
  const std::vector<Eigen::Vector3f> no_seeds;
  auto groups = group_viewpoints(set.viewpoints, inliers.points(), pieces, with_history ? history_.centroids : no_seeds,
                                 bvh, config_.route);
  out.stats.grouping_ms = elapsed_ms(t);

  t = platform::cpu_stopwatch_now();
  // Eq. 12: the first m groups of the last sequence, each matched to the current group nearest
  // in chamfer distance (and taken out of the choice); a group farther than the match radius
  // from every current one (flown, or gone from the prediction) ends the matching.
  std::vector<std::uint32_t> prefix;
  if (with_history) {
    std::vector<std::uint8_t> taken(groups.size(), 0);
    std::vector<std::vector<Eigen::Vector3f>> members(groups.size());
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (std::uint32_t v : groups[g].members) members[g].push_back(set.viewpoints[v].position);
    for (std::size_t k = 0; k < std::min(config_.matched_groups, history_.sequence.size()); ++k) {
      std::size_t best = groups.size();
      float best_cd = std::numeric_limits<float>::infinity();
      for (std::size_t g = 0; g < groups.size(); ++g) {
        if (taken[g] != 0) continue;
        const float cd = chamfer_distance(history_.sequence[k], members[g]);
        if (cd < best_cd) {
          best_cd = cd;
          best = g;
        }
      }
      if (best == groups.size() || best_cd > config_.effective_match_radius()) break;
      taken[best] = 1;
      prefix.push_back(std::uint32_t(best));
    }
  }
  out.stats.matched = prefix.size();
  out.stats.lead = reached_lead ? LeadOutcome::kReached : set.lead;
  const long lead = set.lead == LeadOutcome::kKept ? 0 : -1;  // a kept lead is viewpoints[0]
  if (auto status = plan_route(input.drone, set.viewpoints, std::move(groups), prefix, lead, bvh, config_.route, input.route_end,
                               pool_.get(), out.route);
      !status.is_ok())
    return status;
  out.stats.route_ms = elapsed_ms(t);

  // What the next cycle needs.
  history_.valid = true;
  history_.mean_edge = mean_edge;
  history_.viewpoints.viewpoints = set.viewpoints;
  history_.viewpoints.lead = out.route.order.empty() ? -1 : long(out.route.order.front());
  history_.viewpoints.observations.assign(set.viewpoints.size(), {});
  for (std::size_t v = 0; v < set.viewpoints.size(); ++v)
    for (std::uint32_t g : set.seen[v]) history_.viewpoints.observations[v].push_back(targets.points[g]);
  history_.centroids.clear();
  for (const auto& g : out.route.groups) history_.centroids.push_back(g.centroid);
  history_.sequence.clear();
  for (std::uint32_t g : out.route.group_sequence) {
    std::vector<Eigen::Vector3f> members;
    for (std::uint32_t v : out.route.groups[g].members) members.push_back(set.viewpoints[v].position);
    history_.sequence.push_back(std::move(members));
  }
  out.viewpoints = std::move(set.viewpoints);
  out.reused = std::move(set.reused);
  out.stats.total_ms = elapsed_ms(t0);
  return platform::Status::ok();
}

}  // namespace flyco::planning
