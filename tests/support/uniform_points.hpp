// SPDX-License-Identifier: Apache-2.0
#pragma once
// Points drawn uniformly in the cube [-half, half]^3 from a fixed seed, for the tests of point
// indexes (the k-d tree, the cell thinner) against brute-force answers.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace flyco::test {

inline std::vector<Eigen::Vector3f> uniform_points(std::size_t n, std::uint32_t seed, float half) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-half, half);
  std::vector<Eigen::Vector3f> points(n);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  return points;
}

}  // namespace flyco::test
