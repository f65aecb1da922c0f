// SPDX-License-Identifier: Apache-2.0
#pragma once
// Farthest-point sampling: `count` points spread over a set, each the farthest from those
// chosen so far (starting from the point nearest the centroid, so the result does not depend
// on the input order's first element). O(n * count). `scratch` (4 n floats) is reused between
// calls so that a caller on a periodic thread does not allocate once it has grown.
#include <Eigen/Core>
#include <span>
#include <vector>

namespace flyco::geometry {

void farthest_point_sample(std::span<const Eigen::Vector3f> points, std::size_t count, std::vector<std::size_t>& chosen,
                           std::vector<float>& scratch);

}  // namespace flyco::geometry
