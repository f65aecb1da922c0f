// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/viewpoint_generation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace flyco::planning {
namespace {

struct Candidate {
  Viewpoint vp;
  std::vector<std::uint32_t> seen;  // target indices (into `targets`), not vertex indices
};

// Targets in `seen` not yet covered.
std::size_t gain(const std::vector<std::uint32_t>& seen, const std::vector<std::uint8_t>& covered) {
  std::size_t g = 0;
  for (std::uint32_t t : seen) g += covered[t] == 0 ? 1 : 0;
  return g;
}

// The coverage-weighted mean pose of a viewpoint and the weaker neighbours it pulls in. Eq. 10
// adds sum (vc_n / vc_i)(p_n - p_i) to p_i; with several neighbours those weights can add up
// to more than one and throw the viewpoint past all of them, so they are normalised together
// with the viewpoint's own weight (one), which keeps the result among the merged poses. The
// view direction is merged the same way and turned back into pitch and yaw.
Viewpoint merged_pose(const Candidate& self, const std::vector<const Candidate*>& weaker, const CameraModel& camera) {
  const auto vc_i = float(self.seen.size());
  Eigen::Vector3f p = self.vp.position;
  Eigen::Vector3f d = view_direction(self.vp.pitch, self.vp.yaw);
  float total = 1;
  for (const Candidate* n : weaker) {
    const float w = float(n->seen.size()) / vc_i;
    p += w * n->vp.position;
    d += w * view_direction(n->vp.pitch, n->vp.yaw);
    total += w;
  }
  if (d.squaredNorm() < 1e-8F) d = view_direction(self.vp.pitch, self.vp.yaw);
  return aim(p / total, d, camera);
}

}  // namespace

Unsafe check_viewpoint_position(const Eigen::Vector3f& p, const CoverageProblem& problem,
                                const ViewpointOptions& options) {
  if (!p.allFinite() || p.z() < options.min_height) return Unsafe::kTooLow;
  if (problem.bvh->any_within(p, options.safe_distance)) return Unsafe::kNearMesh;
  if (problem.inliers != nullptr && problem.inliers->inside(p, *problem.bvh)) return Unsafe::kInsideMesh;
  if (problem.obstacles != nullptr && problem.obstacles->clearance(p) < options.safe_distance) return Unsafe::kNearObstacle;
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
  std::vector<std::uint32_t> near;
  open_tree.within(vp.position, problem.camera.max_range, near);
  out.clear();
  const ViewFrustum frustum(vp, problem.camera);
  const auto& points = problem.targets->points;
  const auto& normals = problem.targets->normals;
  // The cheap tests first: most targets in range face away or lie outside the frustum, and only
  // the rest cost an occlusion ray.
  for (std::uint32_t t : near) {
    const std::uint32_t g = open[t];
    if (frustum.sees(points[g], normals[g], *problem.bvh)) out.push_back(t);
  }
  std::sort(out.begin(), out.end());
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

ViewpointSet generate_viewpoints(const CoverageProblem& problem, const ViewpointOptions& options,
                                 const PreviousViewpoints* previous) {
  ViewpointSet result;
  const CoverageTargets& all = *problem.targets;
  // The open targets: not yet observed, and not the face the structure stands on (pointing
  // down below the lowest allowed viewpoint, which no camera above it can see).
  std::vector<std::uint32_t> targets;
  for (std::uint32_t g = 0; g < all.points.size(); ++g) {
    if (problem.observed != nullptr && problem.observed->observed(all.points[g])) continue;
    if (all.normals[g].z() < -0.5F && all.points[g].z() < options.min_height) continue;
    targets.push_back(g);
  }
  result.targets = targets.size();
  if (targets.empty()) return result;
  std::vector<Eigen::Vector3f> target_points(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) target_points[t] = all.points[targets[t]];
  PointKdTree target_tree;
  target_tree.build(target_points);

  std::vector<Candidate> reused;
  if (previous != nullptr) {
    std::vector<Eigen::Vector3f> now;
    for (std::size_t i = 0; i < previous->viewpoints.size(); ++i) {
      const Viewpoint& vp = previous->viewpoints[i];
      if (check_viewpoint_position(vp.position, problem, options) != Unsafe::kSafe) continue;
      Candidate c{vp, {}};
      visible_targets(vp, problem, target_tree, targets, c.seen);
      if (c.seen.empty()) continue;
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
    const float inv = 1.0F / options.candidate_spacing;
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
  std::vector<Candidate> pool;
  auto try_candidate = [&](const Eigen::Vector3f& v, const Eigen::Vector3f& p) {
    ++result.candidates;
    if (check_viewpoint_position(p, problem, options) != Unsafe::kSafe) return false;
    ++result.safe_candidates;
    Candidate c{aim(p, v - p, problem.camera), {}};
    visible_targets(c.vp, problem, target_tree, targets, c.seen);
    if (c.seen.empty()) return false;
    pool.push_back(std::move(c));
    return true;
  };
  for (std::uint32_t t : seeds) {
    const Eigen::Vector3f& v = target_points[t];
    const Eigen::Vector3f& n = all.normals[targets[t]];
    bool any = false;
    for (const float side : {1.0F, -1.0F}) any = try_candidate(v, v + side * options.viewing_distance * n) || any;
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
          any = try_candidate(v, v + distance * d);
        }
        if (any) break;
      }
      if (any) break;
    }
  }

  std::vector<std::uint8_t> coverable(targets.size(), 0), covered(targets.size(), 0);
  for (const auto* set : {&reused, &pool})
    for (const Candidate& c : *set)
      for (std::uint32_t t : c.seen) coverable[t] = 1;
  result.coverable = std::size_t(std::count(coverable.begin(), coverable.end(), 1));
  std::size_t left = result.coverable;

  std::vector<Candidate> chosen;
  auto take = [&](Candidate&& c, bool from_last) {
    for (std::uint32_t t : c.seen) {
      if (coverable[t] == 0) {  // a merged pose can see what no candidate did
        coverable[t] = 1;
        ++result.coverable;
        ++left;
      }
      if (covered[t] == 0) --left;
      covered[t] = 1;
    }
    chosen.push_back(std::move(c));
    result.reused.push_back(from_last ? 1 : 0);
  };
  for (Candidate& c : reused)
    if (gain(c.seen, covered) > 0) take(std::move(c), true);

  // Eq. 10, strongest first.
  std::vector<std::uint32_t> order(pool.size());
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return pool[a].seen.size() > pool[b].seen.size(); });
  std::vector<Eigen::Vector3f> pool_points(pool.size());
  for (std::size_t i = 0; i < pool.size(); ++i) pool_points[i] = pool[i].vp.position;
  PointKdTree pool_tree;
  pool_tree.build(pool_points);
  std::vector<std::uint8_t> alive(pool.size(), 1);
  std::vector<std::uint32_t> near;
  std::vector<const Candidate*> weaker;
  std::vector<std::uint32_t> merged_seen;
  for (std::uint32_t i : order) {
    if (left == 0) break;
    if (alive[i] == 0) continue;
    alive[i] = 0;
    pool_tree.within(pool[i].vp.position, options.merge_radius, near);
    weaker.clear();
    for (std::uint32_t n : near)
      if (alive[n] != 0 && pool[n].seen.size() < pool[i].seen.size()) weaker.push_back(&pool[n]);
    Candidate c = pool[i];
    if (!weaker.empty()) {
      const Viewpoint vp = merged_pose(pool[i], weaker, problem.camera);
      if (check_viewpoint_position(vp.position, problem, options) == Unsafe::kSafe) {
        visible_targets(vp, problem, target_tree, targets, merged_seen);
        // Keep the pull only if the merged pose sees at least as much of what is left.
        if (gain(merged_seen, covered) >= gain(c.seen, covered)) c = {vp, merged_seen};
      }
      for (std::uint32_t n : near)
        if (pool[n].seen.size() < pool[i].seen.size()) alive[n] = 0;
    }
    if (gain(c.seen, covered) > 0) take(std::move(c), false);
  }
  // The pruning may have removed the only candidate that saw some vertex: cover what is left
  // greedily from the whole pool, largest gain first.
  while (left > 0) {
    std::size_t best = pool.size(), best_gain = 0;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      const std::size_t g = gain(pool[i].seen, covered);
      if (g > best_gain) {
        best_gain = g;
        best = i;
      }
    }
    if (best == pool.size()) break;
    take(Candidate(pool[best]), false);
  }
  // Minimal set: drop, weakest first, any new viewpoint whose every target another one also sees.
  std::vector<std::uint32_t> multiplicity(targets.size(), 0);
  for (const Candidate& c : chosen)
    for (std::uint32_t t : c.seen) ++multiplicity[t];
  std::vector<std::uint32_t> by_size(chosen.size());
  std::iota(by_size.begin(), by_size.end(), 0U);
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return chosen[a].seen.size() < chosen[b].seen.size(); });
  std::vector<std::uint8_t> keep(chosen.size(), 1);
  for (std::uint32_t i : by_size) {
    if (result.reused[i] != 0) continue;
    const bool redundant =
        std::all_of(chosen[i].seen.begin(), chosen[i].seen.end(), [&](std::uint32_t t) { return multiplicity[t] > 1; });
    if (!redundant) continue;
    keep[i] = 0;
    for (std::uint32_t t : chosen[i].seen) --multiplicity[t];
  }
  std::vector<std::uint8_t> reused_flags;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (keep[i] == 0) continue;
    result.viewpoints.push_back(chosen[i].vp);
    std::vector<std::uint32_t> seen;
    seen.reserve(chosen[i].seen.size());
    for (std::uint32_t t : chosen[i].seen) seen.push_back(targets[t]);
    result.seen.push_back(std::move(seen));
    reused_flags.push_back(result.reused[i]);
  }
  result.reused = std::move(reused_flags);
  result.covered = result.coverable - left;
  return result;
}

}  // namespace flyco::planning
