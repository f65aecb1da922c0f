// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/surface_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <utility>

namespace flyco::planning {
namespace {

constexpr double kMinArea = 1e-10;  // m^2: below this a triangle has no normal to speak of

std::string edge_name(std::uint32_t a, std::uint32_t b) {
  return "(" + std::to_string(std::min(a, b)) + ", " + std::to_string(std::max(a, b)) + ")";
}

}  // namespace

platform::Status check_mesh(const SurfaceMesh& mesh, MeshCheck* report) {
  MeshCheck check;
  auto done = [&](platform::Status s) {
    if (report) *report = check;
    return s;
  };
  if (mesh.vertices.empty() || mesh.triangles.empty())
    return done(platform::Status::error("mesh: empty (" + std::to_string(mesh.vertices.size()) + " vertices, " +
                                        std::to_string(mesh.triangles.size()) + " triangles)"));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite()) return done(platform::Status::error("mesh: vertex " + std::to_string(i) + " is not finite"));
  std::string first_degenerate;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;  // undirected edge key, triangle
  edges.reserve(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::uint32_t v : tri)
      if (v >= mesh.vertices.size())
        return done(platform::Status::error("mesh: triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) +
                                            " of " + std::to_string(mesh.vertices.size())));
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                          c = mesh.vertices[tri[2]].cast<double>();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    check.area += area;
    check.volume += a.dot(b.cross(c)) / 6.0;
    if (area < kMinArea) {
      if (check.degenerate_triangles++ == 0) first_degenerate = std::to_string(t);
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = tri[std::size_t(k)], w = tri[std::size_t((k + 1) % 3)];
      edges.emplace_back((std::uint64_t(std::min(u, w)) << 32) | std::max(u, w), std::uint32_t(t));
    }
  }
  std::sort(edges.begin(), edges.end());
  std::string first_boundary, first_non_manifold;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    const std::size_t uses = j - i;
    const auto a = std::uint32_t(edges[i].first >> 32), b = std::uint32_t(edges[i].first & 0xffffffffU);
    if (uses == 1 && check.boundary_edges++ == 0) first_boundary = edge_name(a, b);
    if (uses > 2 && check.non_manifold_edges++ == 0) first_non_manifold = edge_name(a, b);
    i = j;
  }
  if (check.degenerate_triangles > 0)
    return done(platform::Status::error("mesh: " + std::to_string(check.degenerate_triangles) +
                                        " triangles of zero area, the first is triangle " + first_degenerate));
  if (check.non_manifold_edges > 0)
    return done(platform::Status::error("mesh: not a manifold: " + std::to_string(check.non_manifold_edges) +
                                        " edges are shared by three or more triangles, the first is " + first_non_manifold));
  if (check.boundary_edges > 0)
    return done(platform::Status::error("mesh: not closed: " + std::to_string(check.boundary_edges) +
                                        " edges bound a hole, the first is " + first_boundary));
  if (check.volume <= 0)
    return done(platform::Status::error("mesh: inside out: its triangles enclose a volume of " +
                                        std::to_string(check.volume) + " m^3 (they must turn counter-clockwise seen from outside)"));
  return done(platform::Status::ok());
}

std::vector<Eigen::Vector3f> vertex_normals(const SurfaceMesh& mesh) {
  std::vector<Eigen::Vector3f> n(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& tri : mesh.triangles) {
    if (tri[0] >= n.size() || tri[1] >= n.size() || tri[2] >= n.size()) continue;
    const Eigen::Vector3f& a = mesh.vertices[tri[0]];
    // The cross product's length is twice the area: that is the weighting.
    const Eigen::Vector3f face = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    for (std::uint32_t v : tri) n[v] += face;
  }
  for (Eigen::Vector3f& v : n)
    if (v.squaredNorm() > 0) v.normalize();
  return n;
}

}  // namespace flyco::planning
