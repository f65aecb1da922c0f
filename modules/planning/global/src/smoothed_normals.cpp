// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/smoothed_normals.hpp"

#include <cstdint>
#include <vector>

#include "flyco/planning/point_kd_tree.hpp"

namespace flyco::planning {
namespace {

// A neighbour counts when its normal is less than about 100 degrees from the target's: the
// two facets of a staircase step are 90 degrees apart, a thin member's far face 180.
constexpr float kSameSide = -0.17F;

}  // namespace

void smooth_target_normals(CoverageTargets& targets, float radius) {
  if (!(radius > 0) || targets.points.empty()) return;
  PointKdTree tree;
  tree.build(targets.points);
  std::vector<Eigen::Vector3f> smoothed(targets.normals.size());
  std::vector<std::uint32_t> near;
  for (std::size_t i = 0; i < targets.points.size(); ++i) {
    const Eigen::Vector3f& own = targets.normals[i];
    tree.within(targets.points[i], radius, near);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const std::uint32_t j : near)
      if (targets.normals[j].dot(own) > kSameSide) sum += targets.areas[j] * targets.normals[j];
    const float norm = sum.norm();
    smoothed[i] = norm > 1e-6F ? Eigen::Vector3f(sum / norm) : own;
  }
  targets.normals = std::move(smoothed);
}

}  // namespace flyco::planning
