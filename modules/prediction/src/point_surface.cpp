// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/point_surface.hpp"

#include "point_buckets.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace flyco::prediction {

void densify_surface(std::span<const Eigen::Vector3f> kept, const SolidMesh& mesh, const DensifyOptions& o,
                     std::vector<Eigen::Vector3f>& out) {
  out.assign(kept.begin(), kept.end());
  double area = 0;
  std::vector<double> areas(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    areas[t] = 0.5 * double((mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]).norm());
    area += areas[t];
  }
  float rho = o.rho;
  const std::size_t budget = SurfaceLimits::kMaxPoints > out.size() ? SurfaceLimits::kMaxPoints - out.size() : 0;
  if (budget == 0) return;
  if (area / double(rho * rho) > double(budget)) rho = float(std::sqrt(area / double(budget)));
  // Kept points bucketed at rho: a sample within rho of one adds nothing.
  const PointBuckets kept_points(kept, rho);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<float> u(0, 1);
  // The face the structure stands on is closed for the planner but no camera sees it.
  const bool grounded = std::isfinite(o.ground_z);
  for (std::size_t t = 0; t < mesh.triangles.size() && out.size() < SurfaceLimits::kMaxPoints; ++t) {
    const auto& tri = mesh.triangles[t];
    if (o.skip_vertices != nullptr &&
        ((*o.skip_vertices)[tri[0]] != 0 || (*o.skip_vertices)[tri[1]] != 0 || (*o.skip_vertices)[tri[2]] != 0)) {
      continue;
    }
    const Eigen::Vector3f& a0 = mesh.vertices[tri[0]];
    const Eigen::Vector3f& a1 = mesh.vertices[tri[1]];
    const Eigen::Vector3f& a2 = mesh.vertices[tri[2]];
    if (grounded) {
      const Eigen::Vector3f normal = (a1 - a0).cross(a2 - a0);
      const float top = std::max({a0.z(), a1.z(), a2.z()});
      if (top <= o.ground_z + o.ground_band && normal.z() < -0.5F * normal.norm()) continue;
    }
    const double expected = areas[t] / double(rho * rho);
    const int n = int(expected) + (u(rng) < float(expected - std::floor(expected)) ? 1 : 0);
    for (int s = 0; s < n && out.size() < SurfaceLimits::kMaxPoints; ++s) {
      const float a = std::sqrt(u(rng)), b = u(rng);
      const Eigen::Vector3f p = (1 - a) * a0 + a * (1 - b) * a1 + a * b * a2;
      if (!kept_points.any_within(p)) out.push_back(p);
    }
  }
}

platform::Status surface_from_points(std::span<const Eigen::Vector3f> points, float rho, float ground_z,
                                     const PointSurfaceConfig& config, PredictedSurface& out) {
  if (points.size() < 16) return platform::Status::error("surface from points: fewer than 16 points");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9F), hi = Eigen::Vector3f::Constant(-1e9F);
  for (const auto& p : points) {
    if (!p.allFinite()) return platform::Status::error("surface from points: a point is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Cells about as wide as the points are apart, so that one cell of closing joins them into a
  // shell: spacing ~ sqrt(area / n), area ~ that of the bounding box's faces.
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(Eigen::Vector3f::Constant(1e-3F));
  const float area = 2 * (extent.x() * extent.y() + extent.y() * extent.z() + extent.z() * extent.x());
  const float cell = std::max(std::sqrt(area / float(points.size())), extent.maxCoeff() / float(config.max_cells_per_axis));
  VoxelGrid solid;
  const Eigen::Vector3f origin = lo - Eigen::Vector3f::Constant(2 * cell);
  const Eigen::Vector3i n = ((extent + Eigen::Vector3f::Constant(4 * cell)) / cell).array().ceil().cast<int>();
  solid.reset(origin, cell, n.x(), n.y(), n.z());
  VoxelGrid occupied = solid;
  for (const auto& p : points) {
    const Eigen::Vector3i c = occupied.cell_of(p);
    if (occupied.inside(c.x(), c.y(), c.z())) occupied.at(c.x(), c.y(), c.z()) = 1;
  }
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        if (occupied.at(i, j, k) == 0) continue;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (solid.inside(i + dx, j + dy, k + dz)) solid.at(i + dx, j + dy, k + dz) = 1;
            }
      }
  std::vector<std::uint8_t> reached;
  std::vector<std::size_t> stack;
  fill_enclosed_cavities(solid, reached, stack);
  fill_diagonal_squares(solid);
  SolidMesh mesh;
  mesh_solid(solid, mesh);
  if (mesh.triangles.empty()) return platform::Status::error("surface from points: no surface");
  DensifyOptions options;
  options.rho = rho;
  options.ground_z = ground_z;
  options.ground_band = 1.01F * cell;
  densify_surface(points, mesh, options, out.points);
  out.vertices = std::move(mesh.vertices);
  out.triangles = std::move(mesh.triangles);
  return platform::Status::ok();
}

}  // namespace flyco::prediction
