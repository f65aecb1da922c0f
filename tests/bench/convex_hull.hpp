// SPDX-License-Identifier: Apache-2.0
#pragma once
// The convex hull of a point set as triangles (CGAL's quickhull, kept in its own translation
// unit so only it pays for CGAL's templates): the prediction benchmark's hull baseline.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace flyco::bench {

void convex_hull(std::span<const Eigen::Vector3f> points, std::vector<Eigen::Vector3f>& vertices,
                 std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace flyco::bench
