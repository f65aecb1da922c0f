// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/viewpoint_generation.hpp"

#include "viewpoint_selection.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace flyco::planning {

Unsafe check_viewpoint_position(const Eigen::Vector3f& p, const CoverageProblem& problem,
                                const ViewpointOptions& options) {
  if (!p.allFinite() || p.z() < options.min_height) return Unsafe::kTooLow;
  if (problem.bvh->any_within(p, options.safe_distance)) return Unsafe::kNearMesh;
  if (problem.inliers != nullptr && problem.inliers->inside(p, *problem.bvh)) return Unsafe::kInsideMesh;
  if (problem.obstacles != nullptr && problem.obstacles->clearance(p) < options.safe_distance) return Unsafe::kNearObstacle;
  if (problem.obstacles != nullptr && !problem.obstacles->reachable(p)) return Unsafe::kUnreachable;
  return Unsafe::kSafe;
}

CoverageTargets sample_surface(const SurfaceMesh& mesh, float spacing) {
  CoverageTargets out;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[tri[0]];
    const Eigen::Vector3f ab = mesh.vertices[tri[1]] - a, ac = mesh.vertices[tri[2]] - a;
    const Eigen::Vector3f n = ab.cross(ac);
    const float area = 0.5F * n.norm();
    if (!(area > 0)) continue;
    const Eigen::Vector3f unit = n / (2 * area);
    // k^2 congruent sub-triangles of about spacing^2 / 2 each; their centroids.
    const int k = std::max(1, int(std::ceil(std::sqrt(2.0F * area) / spacing)));
    const float sub_area = area / float(k * k);
    auto add = [&](float u, float v) {
      out.points.push_back(a + u * ab + v * ac);
      out.normals.push_back(unit);
      out.areas.push_back(sub_area);
    };
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        add((float(i) + 1.0F / 3) / float(k), (float(j) + 1.0F / 3) / float(k));
        if (i + j < k - 1) add((float(i) + 2.0F / 3) / float(k), (float(j) + 2.0F / 3) / float(k));
      }
  }
  return out;
}

void visible_targets(const Viewpoint& vp, const CoverageProblem& problem, const PointKdTree& open_tree,
                     const std::vector<std::uint32_t>& open, std::vector<std::uint32_t>& out) {
  out = detail::Visibility(problem, open_tree, open).evaluate(vp, true).seen;
}

float unidirectional_chamfer(const std::vector<Eigen::Vector3f>& now, const std::vector<Eigen::Vector3f>& before) {
  if (now.empty()) return 0;
  if (before.empty()) return std::numeric_limits<float>::infinity();
  double sum = 0;
  for (const Eigen::Vector3f& p : now) {
    float best = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector3f& q : before) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(double(best));
  }
  return float(sum / double(now.size()));
}

const char* to_string(LeadOutcome outcome) {
  switch (outcome) {
    case LeadOutcome::kNoLead: return "none";
    case LeadOutcome::kReached: return "reached";
    case LeadOutcome::kKept: return "kept";
    case LeadOutcome::kUnsafe: return "unsafe";
    case LeadOutcome::kNothingLeft: return "nothing left to see";
  }
  return "?";
}

ViewpointSet generate_viewpoints(const CoverageProblem& problem, const ViewpointOptions& options,
                                 const PreviousViewpoints* previous) {
  ViewpointSet result;
  const CoverageTargets& all = *problem.targets;
  // The open targets: not yet observed, and not the face the structure stands on (pointing
  // down below the lowest allowed viewpoint, which no camera above it can see).
  std::vector<std::uint32_t> targets;
  for (std::uint32_t g = 0; g < all.points.size(); ++g) {
    if (problem.observed != nullptr && problem.observed->observed(all.points[g], all.normals[g])) continue;
    if (all.normals[g].z() < -0.5F && all.points[g].z() < options.min_height) continue;
    targets.push_back(g);
  }
  result.targets = targets.size();
  if (targets.empty()) {
    if (previous != nullptr && previous->lead >= 0) result.lead = LeadOutcome::kNothingLeft;
    return result;
  }
  std::vector<Eigen::Vector3f> target_points(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) target_points[t] = all.points[targets[t]];
  PointKdTree target_tree;
  target_tree.build(target_points);

  const detail::Visibility visibility(problem, target_tree, targets);
  std::vector<detail::Candidate> reused;
  if (previous != nullptr) {
    std::vector<Eigen::Vector3f> now;
    for (std::size_t i = 0; i < previous->viewpoints.size(); ++i) {
      const bool is_lead = previous->lead >= 0 && i == std::size_t(previous->lead);
      const Viewpoint& vp = previous->viewpoints[i];
      if (const Unsafe unsafe = check_viewpoint_position(vp.position, problem, options); unsafe != Unsafe::kSafe) {
        if (unsafe == Unsafe::kUnreachable) ++result.unreachable;
        if (is_lead) result.lead = LeadOutcome::kUnsafe;
        continue;
      }
      detail::Candidate c = visibility.evaluate(vp, true);
      if (c.seen.size() < options.effective_min_new_targets()) {
        if (is_lead) result.lead = LeadOutcome::kNothingLeft;
        continue;
      }
      if (is_lead) {  // no chamfer test, and first of the reused
        result.lead = LeadOutcome::kKept;
        reused.insert(reused.begin(), std::move(c));
        continue;
      }
      now.clear();
      for (std::uint32_t t : c.seen) now.push_back(target_points[t]);
      if (i < previous->observations.size() && unidirectional_chamfer(now, previous->observations[i]) < previous->sigma)
        reused.push_back(std::move(c));
    }
  }

  // One seed target per cell of candidate_spacing and facing (the normal's nearest of the six
  // axis directions, so that a wall's end and its side in one cell each get a seed).
  std::vector<std::uint32_t> seeds;
  {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> cells(targets.size());
    const float inv = 1.0F / options.effective_candidate_spacing();
    for (std::uint32_t t = 0; t < targets.size(); ++t) {
      const Eigen::Vector3f q = target_points[t] * inv;
      const Eigen::Vector3f& n = all.normals[targets[t]];
      Eigen::Index axis = 0;
      n.cwiseAbs().maxCoeff(&axis);
      const auto facing = std::uint64_t(axis * 2 + (n[axis] < 0 ? 1 : 0));
      auto key = [](float c) { return std::uint64_t(std::int64_t(std::floor(c)) + (1 << 19)) & 0xfffffU; };
      cells[t] = {(facing << 60) | (key(q.x()) << 40) | (key(q.y()) << 20) | key(q.z()), t};
    }
    std::sort(cells.begin(), cells.end());
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i == 0 || cells[i].first != cells[i - 1].first) seeds.push_back(cells[i].second);
  }
  std::vector<detail::Candidate> pool;
  // The paper's two candidates are kept on their upper bound (no rays yet); a fallback is kept
  // only if it truly sees something, since it stands in for a target no other candidate may see.
  auto try_candidate = [&](const Eigen::Vector3f& v, const Eigen::Vector3f& p, bool must_see) {
    ++result.candidates;
    if (const Unsafe unsafe = check_viewpoint_position(p, problem, options); unsafe != Unsafe::kSafe) {
      if (unsafe == Unsafe::kUnreachable) ++result.unreachable;
      return false;
    }
    ++result.safe_candidates;
    detail::Candidate c = visibility.evaluate(aim(p, v - p, problem.camera), false);
    if (c.admitted.empty() || (must_see && !visibility.sees_any(c))) return false;
    pool.push_back(std::move(c));
    return true;
  };
  for (std::uint32_t t : seeds) {
    const Eigen::Vector3f& v = target_points[t];
    const Eigen::Vector3f& n = all.normals[targets[t]];
    bool any = false;
    for (const float side : {1.0F, -1.0F}) any = try_candidate(v, v + side * options.viewing_distance * n, false) || any;
    if (any) continue;
    // Neither side is safe: an overhang's ceiling close above the lowest allowed height, a
    // recess narrower than the viewing distance. Beyond the paper's two candidates, look from
    // directions tilted off the normal (cones of 30 and 60 degrees, eight around each) and from
    // nearer, and keep the first that is safe and sees something.
    const Eigen::Vector3f helper = std::abs(n.z()) < 0.9F ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
    const Eigen::Vector3f u = n.cross(helper).normalized(), w = n.cross(u);
    for (const float distance : {options.viewing_distance, 0.6F * options.viewing_distance}) {
      for (const float tilt : {float(M_PI) / 6, float(M_PI) / 3}) {
        for (int k = 0; k < 8 && !any; ++k) {
          const float az = float(k) * float(M_PI) / 4;
          const Eigen::Vector3f d = std::cos(tilt) * n + std::sin(tilt) * (std::cos(az) * u + std::sin(az) * w);
          any = try_candidate(v, v + distance * d, true);
        }
        if (any) break;
      }
      if (any) break;
    }
  }

  detail::Selection selection =
      detail::select_viewpoints(std::move(reused), std::move(pool), targets.size(), visibility, problem, options);
  result.coverable = selection.coverable;
  result.covered = selection.covered;
  for (std::size_t i = 0; i < selection.chosen.size(); ++i) {
    result.viewpoints.push_back(selection.chosen[i].vp);
    std::vector<std::uint32_t> seen;
    seen.reserve(selection.chosen[i].seen.size());
    for (std::uint32_t t : selection.chosen[i].seen) seen.push_back(targets[t]);
    result.seen.push_back(std::move(seen));
  }
  result.reused = std::move(selection.reused);
  return result;
}

}  // namespace flyco::planning
