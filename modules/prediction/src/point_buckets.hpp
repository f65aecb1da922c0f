// SPDX-License-Identifier: Apache-2.0
#pragma once
// Points hashed into cubic buckets as wide as the search radius (private to the predictors):
// a query within that radius looks at the 27 buckets around it only.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

namespace flyco::prediction {

class PointBuckets {
 public:
  PointBuckets(std::span<const Eigen::Vector3f> points, float radius) : points_(points), radius_(radius) {
    for (std::uint32_t i = 0; i < points.size(); ++i) buckets_[key(points[i], 0, 0, 0)].push_back(i);
  }
  // Calls f(index) for every point within the radius of p; stops early when f returns false.
  template <class F>
  void for_each_within(const Eigen::Vector3f& p, F&& f) const {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = buckets_.find(key(p, dx, dy, dz));
          if (it == buckets_.end()) continue;
          for (std::uint32_t i : it->second) {
            if ((points_[i] - p).squaredNorm() < radius_ * radius_ && !f(i)) return;
          }
        }
  }
  bool any_within(const Eigen::Vector3f& p) const {
    bool found = false;
    for_each_within(p, [&](std::uint32_t) { return !(found = true); });
    return found;
  }

 private:
  std::uint64_t key(const Eigen::Vector3f& p, int dx, int dy, int dz) const {
    const auto b = [&](float v, int d) { return std::uint64_t(std::int64_t(std::floor(v / radius_)) + d + (1 << 20)) & 0x1FFFFF; };
    return b(p.x(), dx) | (b(p.y(), dy) << 21) | (b(p.z(), dz) << 42);
  }
  std::span<const Eigen::Vector3f> points_;
  float radius_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets_;
};

}  // namespace flyco::prediction
