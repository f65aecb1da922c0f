// SPDX-License-Identifier: Apache-2.0
#pragma once
// Closed test meshes built from voxels: the boundary faces of a set of cells, split into
// triangles counter-clockwise from outside, sharing corner vertices. Any solid whose cells meet
// only face to face (no two cells touching along an edge alone) gives a closed two-manifold, so
// non-convex shapes (a U, an L, a ring) are as easy as a box.
#include <array>
#include <cstdint>
#include <functional>
#include <map>

#include "flyco/planning/surface_mesh.hpp"

namespace flyco::planning::test {

// `solid(i, j, k)` says whether cell (i, j, k) of an nx x ny x nz grid of `cell`-metre cubes,
// with its corner at `origin`, is filled.
inline SurfaceMesh voxel_solid(int nx, int ny, int nz, float cell, const Eigen::Vector3f& origin,
                               const std::function<bool(int, int, int)>& solid) {
  SurfaceMesh m;
  std::map<std::array<int, 3>, std::uint32_t> corner_index;
  auto corner = [&](int i, int j, int k) {
    const std::array<int, 3> key{i, j, k};
    auto it = corner_index.find(key);
    if (it != corner_index.end()) return it->second;
    const auto index = std::uint32_t(m.vertices.size());
    m.vertices.push_back(origin + cell * Eigen::Vector3f(float(i), float(j), float(k)));
    corner_index.emplace(key, index);
    return index;
  };
  auto filled = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && solid(i, j, k);
  };
  // One quad per face between a filled and an empty cell; corners listed counter-clockwise
  // seen from the empty side.
  auto quad = [&](std::array<std::uint32_t, 4> q) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!filled(i, j, k)) continue;
        if (!filled(i + 1, j, k))
          quad({corner(i + 1, j, k), corner(i + 1, j + 1, k), corner(i + 1, j + 1, k + 1), corner(i + 1, j, k + 1)});
        if (!filled(i - 1, j, k)) quad({corner(i, j, k), corner(i, j, k + 1), corner(i, j + 1, k + 1), corner(i, j + 1, k)});
        if (!filled(i, j + 1, k))
          quad({corner(i, j + 1, k), corner(i, j + 1, k + 1), corner(i + 1, j + 1, k + 1), corner(i + 1, j + 1, k)});
        if (!filled(i, j - 1, k)) quad({corner(i, j, k), corner(i + 1, j, k), corner(i + 1, j, k + 1), corner(i, j, k + 1)});
        if (!filled(i, j, k + 1))
          quad({corner(i, j, k + 1), corner(i + 1, j, k + 1), corner(i + 1, j + 1, k + 1), corner(i, j + 1, k + 1)});
        if (!filled(i, j, k - 1)) quad({corner(i, j, k), corner(i, j + 1, k), corner(i + 1, j + 1, k), corner(i + 1, j, k)});
      }
  return m;
}

// A U seen from above: two 2 m thick arms 8 m long joined by a 2 m base, 4 m apart, 6 m tall,
// standing on z = 0 with its opening towards +y.
inline SurfaceMesh u_block() {
  return voxel_solid(8, 8, 6, 1.0F, Eigen::Vector3f(-4, -4, 0), [](int i, int j, int) {
    return j < 2 || i < 2 || i >= 6;
  });
}

inline SurfaceMesh box_block(float sx, float sy, float sz, float cell = 1.0F) {
  const int nx = int(sx / cell), ny = int(sy / cell), nz = int(sz / cell);
  return voxel_solid(nx, ny, nz, cell, Eigen::Vector3f(-0.5F * sx, -0.5F * sy, 0), [](int, int, int) { return true; });
}

}  // namespace flyco::planning::test
