// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/missed_target_record.hpp"

#include <cmath>

namespace flyco::planning {

std::size_t MissedTargetRecord::count_misses(const Viewpoint& viewpoint, const CameraModel& camera, const CoverageTargets& targets,
                                             const TriangleBvh& bvh, const ObservedSurface* observed) {
  if (!viewpoint.position.allFinite() || !std::isfinite(viewpoint.pitch) || !std::isfinite(viewpoint.yaw)) return 0;
  const ViewFrustum frustum(viewpoint, camera);
  const std::uint64_t this_cycle = ++cycles_;
  std::size_t missed = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    const Eigen::Vector3f& p = targets.points[i];
    const Eigen::Vector3f& n = targets.normals[i];
    // The cheap frustum test first, the observed record's lookup next, the occlusion ray last.
    if (!frustum.admits(p, n) || (observed != nullptr && observed->observed(p, n)) || !frustum.sees(p, n, bvh)) continue;
    Misses& m = cells_.at(p, n);
    if (m.last_cycle != this_cycle) {
      m.last_cycle = this_cycle;
      if (++m.count == c_.misses_to_write_off) ++written_off_;
    }
    ++missed;
  }
  return missed;
}

bool MissedTargetRecord::written_off(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, float cos_max) const {
  if (written_off_ == 0) return false;
  bool off = false;
  cells_.visit_near(p, normal, cos_max, [&](const Misses& m) { return off = m.count >= c_.misses_to_write_off; });
  return off;
}

void MissedTargetRecord::clear() {
  cells_.clear();
  written_off_ = 0;
}

}  // namespace flyco::planning
