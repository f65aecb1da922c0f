// SPDX-License-Identifier: Apache-2.0
#include "viewpoint_selection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

namespace flyco::planning::detail {
namespace {

// Targets in `list` not yet covered.
std::size_t gain(const std::vector<std::uint32_t>& list, const std::vector<std::uint8_t>& covered) {
  std::size_t g = 0;
  for (std::uint32_t t : list) g += covered[t] == 0 ? 1 : 0;
  return g;
}

// The best a candidate can still add: exact once known, its upper bound before.
std::size_t bound_gain(const Candidate& c, const std::vector<std::uint8_t>& covered) {
  return gain(c.exact ? c.seen : c.admitted, covered);
}

// The coverage-weighted mean pose of a viewpoint and the weaker neighbours it pulls in. Eq. 10
// adds sum (vc_n / vc_i)(p_n - p_i) to p_i; with several neighbours those weights can add up
// to more than one and throw the viewpoint past all of them, so they are normalised together
// with the viewpoint's own weight (one), which keeps the result among the merged poses. The
// view direction is merged the same way and turned back into pitch and yaw.
Viewpoint merged_pose(const Candidate& self, const std::vector<const Candidate*>& weaker, const CameraModel& camera) {
  const auto vc_i = float(self.admitted.size());
  Eigen::Vector3f p = self.vp.position;
  Eigen::Vector3f d = view_direction(self.vp.pitch, self.vp.yaw);
  float total = 1;
  for (const Candidate* n : weaker) {
    const float w = float(n->admitted.size()) / vc_i;
    p += w * n->vp.position;
    d += w * view_direction(n->vp.pitch, n->vp.yaw);
    total += w;
  }
  if (d.squaredNorm() < 1e-8F) d = view_direction(self.vp.pitch, self.vp.yaw);
  return aim(p / total, d, camera);
}

}  // namespace

void Visibility::admitted(const Viewpoint& vp, std::vector<std::uint32_t>& out) const {
  // Only the frustum within range can admit anything: query the smallest sphere around it
  // rather than the whole range ball. Its far corners lie at angle t off the axis (tan^2 t =
  // tan^2(hfov/2) + tan^2(vfov/2)); the sphere through them and the apex is centred on the
  // axis at R / (2 cos t), with that radius (5.45 m for the 75 x 55 degree camera at 8 m: a
  // third of the ball's volume, and of the candidates the KD-tree returns).
  const CameraModel& cam = problem_.camera;
  const float ta = std::tan(0.5F * cam.hfov), tb = std::tan(0.5F * cam.vfov);
  const float cos_corner = 1.0F / std::sqrt(1.0F + ta * ta + tb * tb);
  float radius = cam.max_range;
  Eigen::Vector3f centre = vp.position;
  if (const float c = cam.max_range / (2.0F * cos_corner); c < cam.max_range) {
    radius = c;
    centre = vp.position + c * view_direction(vp.pitch, vp.yaw);
  }
  std::vector<std::uint32_t> near;
  tree_.within(centre, radius, near);
  out.clear();
  const ViewFrustum frustum(vp, problem_.camera);
  for (std::uint32_t t : near) {
    const std::uint32_t g = open_[t];
    if (frustum.admits(problem_.targets->points[g], problem_.targets->normals[g])) out.push_back(t);
  }
  std::sort(out.begin(), out.end());
}

void Visibility::make_exact(Candidate& c) const {
  if (c.exact) return;
  c.seen.clear();
  const ViewFrustum frustum(c.vp, problem_.camera);
  for (std::uint32_t t : c.admitted) {
    const std::uint32_t g = open_[t];
    if (frustum.sees(problem_.targets->points[g], problem_.targets->normals[g], *problem_.bvh)) c.seen.push_back(t);
  }
  c.exact = true;
}

bool Visibility::sees_any(const Candidate& c) const {
  if (c.exact) return !c.seen.empty();
  const ViewFrustum frustum(c.vp, problem_.camera);
  return std::any_of(c.admitted.begin(), c.admitted.end(), [&](std::uint32_t t) {
    const std::uint32_t g = open_[t];
    return frustum.sees(problem_.targets->points[g], problem_.targets->normals[g], *problem_.bvh);
  });
}

Candidate Visibility::evaluate(const Viewpoint& vp, bool exact) const {
  Candidate c;
  c.vp = vp;
  admitted(vp, c.admitted);
  if (exact) make_exact(c);
  return c;
}

Selection select_viewpoints(std::vector<Candidate> reused, std::vector<Candidate> pool, std::size_t open_count,
                            const Visibility& visibility, const CoverageProblem& problem, const ViewpointOptions& options) {
  Selection out;
  std::vector<std::uint8_t> covered(open_count, 0);
  const std::size_t min_gain = options.effective_min_new_targets();
  auto take = [&](const Candidate& c, bool from_last) {
    for (std::uint32_t t : c.seen) {
      out.covered += covered[t] == 0 ? 1 : 0;
      covered[t] = 1;
    }
    out.chosen.push_back(c);
    out.reused.push_back(from_last ? 1 : 0);
  };
  for (const Candidate& c : reused)
    if (gain(c.seen, covered) >= min_gain) take(c, true);

  // Eq. 10: strongest first, each pulling in and removing its weaker neighbours.
  std::vector<std::uint32_t> order(pool.size());
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return pool[a].admitted.size() > pool[b].admitted.size(); });
  std::vector<Eigen::Vector3f> positions(pool.size());
  for (std::size_t i = 0; i < pool.size(); ++i) positions[i] = pool[i].vp.position;
  PointKdTree pool_tree;
  pool_tree.build(positions);
  std::vector<std::uint8_t> alive(pool.size(), 1);
  std::vector<std::uint32_t> near;
  std::vector<const Candidate*> weaker;
  for (std::uint32_t i : order) {
    if (alive[i] == 0) continue;
    alive[i] = 0;
    if (bound_gain(pool[i], covered) < min_gain) continue;  // too little left for it to add, whatever its rays say
    visibility.make_exact(pool[i]);
    pool_tree.within(pool[i].vp.position, options.merge_radius, near);
    weaker.clear();
    for (std::uint32_t n : near)
      if (alive[n] != 0 && pool[n].admitted.size() < pool[i].admitted.size()) weaker.push_back(&pool[n]);
    Candidate c = pool[i];
    if (!weaker.empty()) {
      const Viewpoint vp = merged_pose(pool[i], weaker, problem.camera);
      if (check_viewpoint_position(vp.position, problem, options) == Unsafe::kSafe) {
        Candidate merged = visibility.evaluate(vp, true);
        // Keep the pull only if the merged pose sees at least as much of what is left.
        if (gain(merged.seen, covered) >= gain(c.seen, covered)) c = std::move(merged);
      }
      for (const Candidate* n : weaker) alive[std::size_t(n - pool.data())] = 0;
    }
    if (gain(c.seen, covered) >= min_gain) take(c, false);
  }

  // The pruning may have removed the only candidate that saw some target: cover what is left
  // greedily from the whole pool, largest gain first. Lazy: a candidate's key is an upper bound
  // of its gain (gains only shrink as coverage grows), made exact when it reaches the top.
  using Entry = std::pair<std::size_t, std::uint32_t>;
  std::priority_queue<Entry> heap;
  for (std::uint32_t i = 0; i < pool.size(); ++i)
    if (const std::size_t g = bound_gain(pool[i], covered); g >= min_gain) heap.push({g, i});
  while (!heap.empty()) {
    const std::uint32_t i = heap.top().second;
    heap.pop();
    visibility.make_exact(pool[i]);
    const std::size_t g = gain(pool[i].seen, covered);
    if (g < min_gain) continue;
    if (heap.empty() || g >= heap.top().first) {
      take(pool[i], false);
    } else {
      heap.push({g, i});
    }
  }
  // Every target any candidate sees is covered now, but for patches too small for a viewpoint.
  out.coverable = out.covered;

  // Minimal set: drop, weakest first, any new viewpoint whose every target another one also sees.
  std::vector<std::uint32_t> multiplicity(open_count, 0);
  for (const Candidate& c : out.chosen)
    for (std::uint32_t t : c.seen) ++multiplicity[t];
  std::vector<std::uint32_t> by_size(out.chosen.size());
  std::iota(by_size.begin(), by_size.end(), 0U);
  std::stable_sort(by_size.begin(), by_size.end(), [&](std::uint32_t a, std::uint32_t b) {
    return out.chosen[a].seen.size() < out.chosen[b].seen.size();
  });
  std::vector<std::uint8_t> keep(out.chosen.size(), 1);
  for (std::uint32_t i : by_size) {
    if (out.reused[i] != 0) continue;
    const auto& seen = out.chosen[i].seen;
    if (!std::all_of(seen.begin(), seen.end(), [&](std::uint32_t t) { return multiplicity[t] > 1; })) continue;
    keep[i] = 0;
    for (std::uint32_t t : seen) --multiplicity[t];
  }
  Selection kept;
  kept.coverable = out.coverable;
  kept.covered = out.covered;
  for (std::size_t i = 0; i < out.chosen.size(); ++i) {
    if (keep[i] == 0) continue;
    kept.chosen.push_back(std::move(out.chosen[i]));
    kept.reused.push_back(out.reused[i]);
  }
  return kept;
}

}  // namespace flyco::planning::detail
