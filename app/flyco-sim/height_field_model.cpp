// SPDX-License-Identifier: Apache-2.0
#include "height_field_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "flyco/prediction/solid_mesher.hpp"

namespace flyco::sim_app {

platform::Status height_field_mesh(const std::vector<Eigen::Vector3f>& points, float cell, planning::SurfaceMesh& out, int max_columns) {
  Eigen::AlignedBox3f box;
  for (const auto& p : points)
    if (p.allFinite()) box.extend(p);
  if (box.isEmpty()) return platform::Status::error("height field: no finite point");
  // One empty column all round, so that the outside reaches every unseen column it touches.
  const Eigen::Vector3f corner = box.min() - Eigen::Vector3f(cell, cell, 0);
  const int nx = int(std::ceil(box.sizes().x() / cell)) + 3, ny = int(std::ceil(box.sizes().y() / cell)) + 3;
  const int nz = int(std::ceil(box.sizes().z() / cell)) + 2;
  if (nx > max_columns || ny > max_columns)
    return platform::Status::error("height field: " + std::to_string(nx) + " x " + std::to_string(ny) + " columns, more than " +
                                   std::to_string(max_columns) + " a side");
  std::vector<int> top(std::size_t(nx) * std::size_t(ny), -1);
  const auto column = [&](int i, int j) { return std::size_t(j) * std::size_t(nx) + std::size_t(i); };
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const int i = std::clamp(int((p.x() - corner.x()) / cell), 0, nx - 1), j = std::clamp(int((p.y() - corner.y()) / cell), 0, ny - 1);
    const int k = std::clamp(int((p.z() - corner.z()) / cell), 0, nz - 2);
    top[column(i, j)] = std::max(top[column(i, j)], k);
  }
  // Columns the outside reaches through empty columns stay empty; the others are unseen inside.
  std::vector<std::uint8_t> outside(top.size(), 0);
  std::vector<std::size_t> stack;
  for (int i = 0; i < nx; ++i)
    for (int j : {0, ny - 1}) stack.push_back(column(i, j));
  for (int j = 0; j < ny; ++j)
    for (int i : {0, nx - 1}) stack.push_back(column(i, j));
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    if (outside[c] || top[c] >= 0) continue;
    outside[c] = 1;
    const int i = int(c % std::size_t(nx)), j = int(c / std::size_t(nx));
    if (i > 0) stack.push_back(c - 1);
    if (i + 1 < nx) stack.push_back(c + 1);
    if (j > 0) stack.push_back(c - std::size_t(nx));
    if (j + 1 < ny) stack.push_back(c + std::size_t(nx));
  }
  double sum = 0;
  int seen = 0;
  for (const int t : top)
    if (t >= 0) sum += t, ++seen;
  const int fill = int(std::lround(sum / std::max(1, seen)));
  prediction::VoxelGrid solid;
  solid.reset(corner, cell, nx, ny, nz);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = column(i, j);
      const int height = top[c] >= 0 ? top[c] : outside[c] ? -1 : fill;
      for (int k = 0; k <= height; ++k) solid.at(i, j, k) = 1;
    }
  prediction::fill_diagonal_squares(solid);
  prediction::SolidMesh mesh;
  prediction::mesh_solid(solid, mesh);
  out.vertices = std::move(mesh.vertices);
  out.triangles = std::move(mesh.triangles);
  return planning::check_mesh(out);
}

}  // namespace flyco::sim_app
