// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/camera_coverage_record.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::planning {

Eigen::Vector3i CameraCoverageRecord::cell_of(const Eigen::Vector3f& p) const {
  return (p / c_.cell).array().floor().cast<int>();
}

namespace {
// The six axis directions a mark's facing is one of: +x, -x, +y, -y, +z, -z.
int facing_of(const Eigen::Vector3f& n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return 2 * int(axis) + (n[axis] < 0 ? 1 : 0);
}
Eigen::Vector3f facing_direction(int f) {
  Eigen::Vector3f d = Eigen::Vector3f::Zero();
  d[f / 2] = (f % 2) != 0 ? -1.0F : 1.0F;
  return d;
}
}  // namespace

std::uint64_t CameraCoverageRecord::key(const Eigen::Vector3i& c, int facing) const {
  const auto field = [](int v) { return std::uint64_t(std::int64_t(v) + (1 << 19)) & 0xFFFFF; };
  return field(c.x()) | (field(c.y()) << 20) | (field(c.z()) << 40) | (std::uint64_t(facing) << 60);
}

std::size_t CameraCoverageRecord::add_view(const PinholeView& view, const CoverageTargets& targets, const TriangleBvh& bvh) {
  if (!view.world_from_camera.matrix().allFinite() || !(view.fx > 0 && view.fy > 0) || view.width <= 0 || view.height <= 0) return 0;
  const Eigen::Isometry3d camera_from_world = view.world_from_camera.inverse(Eigen::Isometry);
  const Eigen::Vector3f eye = view.world_from_camera.translation().cast<float>();
  const float cos_max = std::cos(c_.max_incidence_deg * float(M_PI) / 180.0F);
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
    Mark& mark = cells_[key(cell_of(p), facing_of(targets.normals[i]))];
    if (mark.last_view != this_view) {
      mark.last_view = this_view;
      ++mark.views;
    }
    ++seen;
  }
  return seen;
}

// Calls visit(mark) for each mark next to `p` whose facing is within the incidence of `normal`,
// until it returns true.
template <typename Visit>
void CameraCoverageRecord::visit_marks_near(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, Visit&& visit) const {
  const float cos_max = std::cos(c_.max_incidence_deg * float(M_PI) / 180.0F);
  const Eigen::Vector3i c = cell_of(p);
  for (int f = 0; f < 6; ++f) {
    if (facing_direction(f).dot(normal) < cos_max) continue;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz), f));
          if (it != cells_.end() && visit(it->second)) return;
        }
  }
}

int CameraCoverageRecord::views_of(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  std::uint32_t most = 0;
  visit_marks_near(p, normal, [&](const Mark& m) {
    most = std::max(most, m.views);
    return false;
  });
  return static_cast<int>(most);  // at most the number of views added
}

bool CameraCoverageRecord::observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  bool any = false;
  visit_marks_near(p, normal, [&](const Mark&) { return any = true; });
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
