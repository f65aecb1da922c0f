// SPDX-License-Identifier: Apache-2.0
#pragma once
// The predicted target surface as the global planner takes it: a triangle mesh in metres
// (world ENU), with the checks that must pass before any viewpoint or route is computed. The
// planner's inside tests (paper, Eqs. 8-9) count ray crossings, which only mean something on a
// closed two-manifold; so an empty mesh, a NaN vertex, an index out of range, a triangle of zero
// area, an edge shared by more than two triangles, a hole, or a surface turned inside out is
// refused with what and where.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::planning {

struct SurfaceMesh {
  std::vector<Eigen::Vector3f> vertices;               // m, world
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
};

struct MeshCheck {
  std::size_t boundary_edges = 0;      // edges of one triangle only (holes)
  std::size_t non_manifold_edges = 0;  // edges of three or more triangles
  std::size_t degenerate_triangles = 0;
  double area = 0;                     // m^2
  double volume = 0;                   // m^3 enclosed, negative when the triangles face inwards
};

// Checks `mesh` for the planner; `report` (optional) gets the counts even when it fails. The
// error names the first offending vertex, triangle or edge.
platform::Status check_mesh(const SurfaceMesh& mesh, MeshCheck* report = nullptr);

// Unit vertex normals (area-weighted face normals); zero for a vertex no triangle uses.
std::vector<Eigen::Vector3f> vertex_normals(const SurfaceMesh& mesh);

}  // namespace flyco::planning
