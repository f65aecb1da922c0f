// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/camera_coverage_record.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::planning {

float CameraCoverageRecord::cos_max_incidence() const { return std::cos(c_.max_incidence_deg * float(M_PI) / 180.0F); }

std::size_t CameraCoverageRecord::add_view(const PinholeView& view, const CoverageTargets& targets, const TriangleBvh& bvh) {
  if (!view.world_from_camera.matrix().allFinite() || !(view.fx > 0 && view.fy > 0) || view.width <= 0 || view.height <= 0) return 0;
  const Eigen::Isometry3d camera_from_world = view.world_from_camera.inverse(Eigen::Isometry);
  const Eigen::Vector3f eye = view.world_from_camera.translation().cast<float>();
  const float cos_max = cos_max_incidence();
  const std::uint64_t this_view = ++views_added_;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    const Eigen::Vector3f& p = targets.points[i];
    const Eigen::Vector3f to_eye = eye - p;
    const float range = to_eye.norm();
    if (!(range >= c_.min_range && range <= c_.max_range)) continue;
    if (targets.normals[i].dot(to_eye) < cos_max * range) continue;
    const Eigen::Vector3d c = camera_from_world * p.cast<double>();
    if (c.z() <= 0) continue;
    const double u = view.fx * c.x() / c.z() + view.cx, v = view.fy * c.y() / c.z() + view.cy;
    if (!(u >= 0 && v >= 0 && u < view.width && v < view.height)) continue;
    // Occlusion: from just off the surface (the target's own triangle is not in the way).
    const Eigen::Vector3f start = p + 0.05F * targets.normals[i];
    if (bvh.first_crossing(start, eye) <= 1.0F) continue;
    Mark& mark = cells_.at(p, targets.normals[i]);
    if (mark.last_view != this_view) {
      mark.last_view = this_view;
      ++mark.views;
    }
    ++seen;
  }
  return seen;
}

int CameraCoverageRecord::views_of(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  std::uint32_t most = 0;
  cells_.visit_near(p, normal, cos_max_incidence(), [&](const Mark& m) {
    most = std::max(most, m.views);
    return false;
  });
  return static_cast<int>(most);  // at most the number of views added
}

bool CameraCoverageRecord::observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  bool any = false;
  cells_.visit_near(p, normal, cos_max_incidence(), [&](const Mark&) { return any = true; }, c_.planner_reach);
  return any;
}

double CameraCoverageRecord::covered_share(const CoverageTargets& targets) const {
  double total = 0, seen = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    total += targets.areas[i];
    if (views_of(targets.points[i], targets.normals[i]) >= c_.completion_views) seen += targets.areas[i];
  }
  return total > 0 ? seen / total : 0.0;
}

}  // namespace flyco::planning
