// SPDX-License-Identifier: Apache-2.0
#pragma once
// A 20 x 12 x 10 m block on the ground at the origin as a LiDAR sees it from the -y side: the
// front, the roof and the near halves of both ends (points about 0.3 m apart), and the
// positions it was seen from. Prediction tests use it as their target map.
#include <Eigen/Core>
#include <random>
#include <vector>

namespace flyco::test {

struct BoxTarget {
  std::vector<Eigen::Vector3f> seen;
  std::vector<Eigen::Vector3f> hidden_back;  // the unseen back wall (y = +6), for scoring
  std::vector<Eigen::Vector3f> observers;
};

inline BoxTarget one_sided_box(std::size_t points = 6000, std::uint32_t seed = 9) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  BoxTarget t;
  for (std::size_t i = 0; i < points; ++i) {
    const float a = u(rng), b = u(rng);
    switch (i % 3) {
      case 0: t.seen.emplace_back(-10 + a * 20, -6, b * 10); break;                  // front
      case 1: t.seen.emplace_back(-10 + a * 20, -6 + b * 12, 10); break;             // roof
      default: t.seen.emplace_back(b < 0.5F ? -10.0F : 10.0F, -6 + a * 6, u(rng) * 10); break;  // ends, near half
    }
    if (i % 10 == 0) t.hidden_back.emplace_back(-10 + a * 20, 6, b * 10);
  }
  t.observers = {{0, -30, 15}, {-15, -28, 12}, {15, -28, 12}};
  return t;
}

}  // namespace flyco::test
