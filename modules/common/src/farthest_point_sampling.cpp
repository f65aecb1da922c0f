// SPDX-License-Identifier: Apache-2.0
#include "flyco/geometry/farthest_point_sampling.hpp"

#include <algorithm>
#include <limits>

namespace flyco::geometry {

void farthest_point_sample(std::span<const Eigen::Vector3f> points, std::size_t count, std::vector<std::size_t>& chosen,
                           std::vector<float>& scratch) {
  chosen.clear();
  if (points.empty() || count == 0) return;
  const std::size_t n = points.size();
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= float(n);
  std::size_t next = 0;
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const float d = (points[i] - centroid).squaredNorm();
    if (d < best) {
      best = d;
      next = i;
    }
  }
  // The scratch holds the nearest-chosen distances and the points as three coordinate arrays:
  // laid out so, each pass over the set (n x count of them, 33M for a prediction request) runs
  // in SIMD lanes, where it was one point at a time.
  scratch.resize(4 * n);
  const auto col = [&](std::size_t k) { return Eigen::Map<Eigen::ArrayXf>(scratch.data() + k * n, Eigen::Index(n)); };
  Eigen::Map<Eigen::ArrayXf> nearest = col(0), xs = col(1), ys = col(2), zs = col(3);
  for (std::size_t i = 0; i < n; ++i) {
    xs[Eigen::Index(i)] = points[i].x();
    ys[Eigen::Index(i)] = points[i].y();
    zs[Eigen::Index(i)] = points[i].z();
  }
  nearest.setConstant(std::numeric_limits<float>::infinity());
  // Blocks of kBlock points: a block's distances are updated and its largest taken while they
  // are in the L1 cache, and the search for the farthest point's index looks in one block.
  constexpr std::size_t kBlock = 512;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  const auto block_length = [&](std::size_t b) { return std::min(kBlock, n - b * kBlock); };
  while (chosen.size() < std::min(count, n)) {
    chosen.push_back(next);
    const Eigen::Vector3f& c = points[next];
    float farthest = -1;
    std::size_t farthest_block = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
      const Eigen::Index at = Eigen::Index(b * kBlock), len = Eigen::Index(block_length(b));
      // x^2 + (y^2 + z^2): the order Eigen's squaredNorm() sums a 3-vector in, so the distances,
      // and with them the choice, are the same to the bit as a per-point squaredNorm().
      auto block = nearest.segment(at, len);
      block = block.min((xs.segment(at, len) - c.x()).square() +
                        ((ys.segment(at, len) - c.y()).square() + (zs.segment(at, len) - c.z()).square()));
      if (const float m = block.maxCoeff(); m > farthest) {
        farthest = m;
        farthest_block = b;
      }
    }
    if (farthest <= 0) break;  // every remaining point coincides with a chosen one
    // The first point at that distance, as a strict "farther than" scan would pick.
    const float* first = nearest.data() + farthest_block * kBlock;
    next = std::size_t(std::find(first, first + block_length(farthest_block), farthest) - nearest.data());
  }
}

}  // namespace flyco::geometry
