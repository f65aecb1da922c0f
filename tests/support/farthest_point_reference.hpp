// SPDX-License-Identifier: Apache-2.0
#pragma once
// Farthest-point sampling one point at a time, as geometry::farthest_point_sample did before
// it ran over coordinate arrays in SIMD lanes: the reference its results must equal to the
// bit, and the baseline its benchmark is measured against.
#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <span>
#include <vector>

namespace flyco::test {

inline std::vector<std::size_t> farthest_point_reference(std::span<const Eigen::Vector3f> points, std::size_t count) {
  std::vector<std::size_t> chosen;
  if (points.empty() || count == 0) return chosen;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= float(points.size());
  std::size_t next = 0;
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (const float d = (points[i] - centroid).squaredNorm(); d < best) {
      best = d;
      next = i;
    }
  }
  std::vector<float> nearest(points.size(), std::numeric_limits<float>::infinity());
  while (chosen.size() < std::min(count, points.size())) {
    chosen.push_back(next);
    float farthest = -1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      nearest[i] = std::min(nearest[i], (points[i] - points[chosen.back()]).squaredNorm());
      if (nearest[i] > farthest) {
        farthest = nearest[i];
        next = i;
      }
    }
    if (farthest <= 0) break;
  }
  return chosen;
}

}  // namespace flyco::test
