// SPDX-License-Identifier: Apache-2.0
#include "flyco/geometry/farthest_point_sampling.hpp"

#include <algorithm>
#include <limits>

namespace flyco::geometry {

void farthest_point_sample(std::span<const Eigen::Vector3f> points, std::size_t count, std::vector<std::size_t>& chosen,
                           std::vector<float>& nearest) {
  chosen.clear();
  if (points.empty() || count == 0) return;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= float(points.size());
  std::size_t next = 0;
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float d = (points[i] - centroid).squaredNorm();
    if (d < best) {
      best = d;
      next = i;
    }
  }
  nearest.assign(points.size(), std::numeric_limits<float>::infinity());
  while (chosen.size() < std::min(count, points.size())) {
    chosen.push_back(next);
    const Eigen::Vector3f& c = points[next];
    float farthest = -1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      nearest[i] = std::min(nearest[i], (points[i] - c).squaredNorm());
      if (nearest[i] > farthest) {
        farthest = nearest[i];
        next = i;
      }
    }
    if (farthest <= 0) break;  // every remaining point coincides with a chosen one
  }
}

}  // namespace flyco::geometry
