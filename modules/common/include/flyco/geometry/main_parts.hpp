// SPDX-License-Identifier: Apache-2.0
#pragma once
// The main parts of a point set: points are linked when their cells of `link` metres touch
// (26-neighbours), and a part is kept when it holds at least `min_share` of the largest part's
// points. Used to drop a few stray points far from the body (a tree the segmentation once
// took for the target) before farthest-point sampling, which would pick every one of them
// because they are far from everything else. O(n) expected, with a hash of the occupied cells.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace flyco::geometry {

struct MainPartsStats {
  std::size_t parts = 0;    // connected parts found
  std::size_t kept_parts = 0;
  std::size_t dropped_points = 0;
};

// `keep` receives the indices of the points kept, in input order. Non-finite points are
// dropped. `link` must be positive.
MainPartsStats keep_main_parts(std::span<const Eigen::Vector3f> points, float link, double min_share, std::vector<std::uint32_t>& keep);

}  // namespace flyco::geometry
