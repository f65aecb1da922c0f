// SPDX-License-Identifier: Apache-2.0
#include "convex_hull.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

namespace flyco::bench {

void convex_hull(std::span<const Eigen::Vector3f> points, std::vector<Eigen::Vector3f>& vertices,
                 std::vector<std::array<std::uint32_t, 3>>& triangles) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  std::vector<K::Point_3> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y(), p.z());
  Mesh hull;
  CGAL::convex_hull_3(in.begin(), in.end(), hull);
  vertices.clear();
  triangles.clear();
  for (auto v : hull.vertices()) {
    const auto& p = hull.point(v);
    vertices.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  }
  for (auto f : hull.faces()) {
    std::array<std::uint32_t, 3> t{};
    int n = 0;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (n < 3) t[std::size_t(n)] = std::uint32_t(v.idx());
      ++n;
    }
    if (n == 3) triangles.push_back(t);
  }
}

}  // namespace flyco::bench
