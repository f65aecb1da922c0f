// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/camera_coverage_record.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::planning {
namespace {

// add_view's and recheck's `eligible`: empty lets every target through; otherwise it must have
// one entry per target (of another length it belongs to another mesh, and lets none through).
bool mask_fits(std::span<const std::uint8_t> eligible, const CoverageTargets& targets) {
  return eligible.empty() || eligible.size() == targets.points.size();
}
bool passes(std::span<const std::uint8_t> eligible, std::size_t i) { return eligible.empty() || eligible[i] != 0; }

}  // namespace

float CameraCoverageRecord::cos_max_incidence() const { return std::cos(c_.max_incidence_deg * float(M_PI) / 180.0F); }

bool CameraCoverageRecord::usable(const PinholeView& view) {
  return view.world_from_camera.matrix().allFinite() && view.fx > 0 && view.fy > 0 && view.width > 0 && view.height > 0;
}

CameraCoverageRecord::ViewGeometry CameraCoverageRecord::geometry_of(const PinholeView& view) {
  return {view, view.world_from_camera.inverse(Eigen::Isometry), view.world_from_camera.translation().cast<float>()};
}

bool CameraCoverageRecord::sees(const ViewGeometry& g, const Eigen::Vector3f& p, const Eigen::Vector3f& normal, const TriangleBvh& bvh,
                                float cos_max) const {
  const PinholeView& view = g.view;
  const Eigen::Vector3f to_eye = g.eye - p;
  const float range = to_eye.norm();
  if (!(range >= c_.min_range && range <= c_.max_range)) return false;
  if (normal.dot(to_eye) < cos_max * range) return false;
  const Eigen::Vector3d c = g.camera_from_world * p.cast<double>();
  if (c.z() <= 0) return false;
  const double u = view.fx * c.x() / c.z() + view.cx, v = view.fy * c.y() / c.z() + view.cy;
  if (!(u >= 0 && v >= 0 && u < view.width && v < view.height)) return false;
  // Occlusion: from just off the surface (the target's own triangle is not in the way).
  const Eigen::Vector3f start = p + 0.05F * normal;
  return bvh.first_crossing(start, g.eye) > 1.0F;
}

void CameraCoverageRecord::keep(const ViewGeometry& view) {
  if (c_.view_log == 0) return;
  if (log_.size() < c_.view_log) {
    log_.push_back(view);  // within the capacity reserved at construction
  } else {
    log_[log_next_] = view;
    log_next_ = (log_next_ + 1) % c_.view_log;
  }
}

void CameraCoverageRecord::log_view(const PinholeView& view) {
  if (usable(view)) keep(geometry_of(view));
}

std::size_t CameraCoverageRecord::add_view(const PinholeView& view, const CoverageTargets& targets, const TriangleBvh& bvh,
                                           std::span<const std::uint8_t> eligible) {
  if (!usable(view)) return 0;
  const ViewGeometry g = geometry_of(view);
  keep(g);
  if (!mask_fits(eligible, targets)) return 0;
  const float cos_max = cos_max_incidence();
  const std::uint64_t this_view = ++views_added_;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    if (!sees(g, targets.points[i], targets.normals[i], bvh, cos_max)) continue;
    Mark& mark = cells_.at(targets.points[i], targets.normals[i]);
    mark.imaged = true;
    if (!passes(eligible, i)) continue;
    if (mark.last_view != this_view) {
      mark.last_view = this_view;
      ++mark.views;
    }
    ++seen;
  }
  return seen;
}

std::size_t CameraCoverageRecord::recheck(const CoverageTargets& targets, const TriangleBvh& bvh,
                                          std::span<const std::uint8_t> eligible) {
  if (log_.empty()) return 0;
  if (!mask_fits(eligible, targets)) return 0;
  const float cos_max = cos_max_incidence();
  const auto wanted = std::uint32_t(std::max(c_.completion_views, 1));
  // A cheap squared-distance test before the call to sees(): most kept views are far from most
  // targets; section 6 of bench_global_planner takes a quarter to a third less time with it.
  const float near2 = c_.min_range * c_.min_range, far2 = c_.max_range * c_.max_range;
  std::size_t gained = 0;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    if (!passes(eligible, i)) continue;
    const Eigen::Vector3f& p = targets.points[i];
    const Eigen::Vector3f& n = targets.normals[i];
    const auto have = std::uint32_t(views_of(p, n));
    if (have >= wanted) continue;
    // Distinct kept views that see the target where it is now; a mark's count is the views
    // that saw its cell, so the target's own cell takes the larger of the two.
    std::uint32_t now = 0;
    for (const ViewGeometry& view : log_) {
      const float d2 = (view.eye - p).squaredNorm();
      if (d2 < near2 || d2 > far2) continue;
      if (sees(view, p, n, bvh, cos_max) && ++now >= wanted) break;
    }
    if (now <= have) continue;
    Mark& mark = cells_.at(p, n);
    mark.views = std::max(mark.views, now);
    mark.imaged = true;
    ++gained;
  }
  return gained;
}

int CameraCoverageRecord::views_of(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  std::uint32_t most = 0;
  cells_.visit_near(
      p, normal, cos_max_incidence(),
      [&](const Mark& m) {
        most = std::max(most, m.views);
        return false;
      },
      std::max(c_.completion_reach, 0));
  return static_cast<int>(most);  // at most the number of views added
}

template <typename Holds>
bool CameraCoverageRecord::any_mark_near(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, int reach, Holds&& holds) const {
  bool any = false;
  cells_.visit_near(p, normal, cos_max_incidence(), [&](const Mark& m) { return any = holds(m); }, std::max(reach, 0));
  return any;
}

bool CameraCoverageRecord::observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  const auto wanted = std::uint32_t(std::max(c_.planner_views, 1));
  return any_mark_near(p, normal, c_.planner_reach, [wanted](const Mark& m) { return m.views >= wanted; });
}

bool CameraCoverageRecord::imaged(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const {
  // Imaged guessed surface is what the predictor moves most from one prediction to the next,
  // and no recheck follows it (only supported targets are rechecked): it keeps a cell's reach
  // whatever planner_reach is (with 0, the water tower's seed 4 flew 400 s round the legs and
  // saw 42 % of the tower; issue 8, session 43).
  return any_mark_near(p, normal, std::max(c_.planner_reach, 1), [](const Mark& m) { return m.imaged; });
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
