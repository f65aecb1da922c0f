// SPDX-License-Identifier: Apache-2.0
#pragma once
// Measures of how much a global route changes from one planning cycle to the next (paper,
// "Injecting consistency awareness"), shared by the consistency tests and the benchmark.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "flyco/planning/global_planner.hpp"

namespace flyco::planning::test {

// The same building, then the prediction refined a little (vertices moved by up to 4 cm).
inline SurfaceMesh nudged(SurfaceMesh m, int cycle) {
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    m.vertices[i] += 0.04F * Eigen::Vector3f(std::sin(float(i) * 1.3F + float(cycle)), std::cos(float(i) * 0.7F + float(cycle)),
                                             0.5F * std::sin(float(i) * 2.1F));
  return m;
}

// Share of the second cycle's viewpoints within 0.2 m and 5 degrees of one in the first.
inline double kept_share(const GlobalPlan& a, const GlobalPlan& b) {
  std::size_t kept = 0;
  for (const auto& q : b.viewpoints)
    for (const auto& p : a.viewpoints)
      if ((p.position - q.position).norm() < 0.2F && std::abs(std::remainder(p.yaw - q.yaw, 2 * float(M_PI))) < 0.09F) {
        ++kept;
        break;
      }
  return b.viewpoints.empty() ? 0.0 : double(kept) / double(b.viewpoints.size());
}

// Of the viewpoints in the first m groups of `a`'s sequence, the share that are in the first m
// groups of `b`'s too (same position within 1 cm).
inline double first_groups_kept(const GlobalPlan& a, const GlobalPlan& b, std::size_t m) {
  std::vector<Eigen::Vector3f> before, after;
  for (std::size_t k = 0; k < m; ++k) {
    if (k < a.route.group_sequence.size())
      for (std::uint32_t v : a.route.groups[a.route.group_sequence[k]].members) before.push_back(a.viewpoints[v].position);
    if (k < b.route.group_sequence.size())
      for (std::uint32_t v : b.route.groups[b.route.group_sequence[k]].members) after.push_back(b.viewpoints[v].position);
  }
  std::size_t kept = 0;
  for (const auto& p : before)
    kept += std::any_of(after.begin(), after.end(), [&](const Eigen::Vector3f& q) { return (p - q).norm() < 0.01F; }) ? 1 : 0;
  return before.empty() ? 0.0 : double(kept) / double(before.size());
}

}  // namespace flyco::planning::test
