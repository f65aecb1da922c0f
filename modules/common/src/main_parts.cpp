// SPDX-License-Identifier: Apache-2.0
#include "flyco/geometry/main_parts.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace flyco::geometry {

namespace {

// 21 bits per axis: +-1e6 cells, far beyond any map around one structure.
std::int64_t cell_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kBias = 1 << 20, kMask = (1 << 21) - 1;
  return ((x + kBias) & kMask) | (((y + kBias) & kMask) << 21) | (((z + kBias) & kMask) << 42);
}

std::uint32_t root_of(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

}  // namespace

MainPartsStats keep_main_parts(std::span<const Eigen::Vector3f> points, float link, double min_share, std::vector<std::uint32_t>& keep) {
  MainPartsStats stats;
  keep.clear();
  if (points.empty() || !(link > 0)) return stats;
  std::unordered_map<std::int64_t, std::uint32_t> cell_index;
  std::vector<Eigen::Vector3i> cells;
  std::vector<std::int64_t> point_cell(points.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Eigen::Vector3i c = (points[i] / link).array().floor().cast<int>();
    const auto [it, added] = cell_index.try_emplace(cell_key(c.x(), c.y(), c.z()), std::uint32_t(cells.size()));
    if (added) cells.push_back(c);
    point_cell[i] = it->second;
  }
  if (cells.empty()) {
    stats.dropped_points = points.size();
    return stats;
  }
  std::vector<std::uint32_t> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0U);
  for (std::uint32_t a = 0; a < cells.size(); ++a) {
    const Eigen::Vector3i& c = cells[a];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cell_index.find(cell_key(c.x() + dx, c.y() + dy, c.z() + dz));
          if (it == cell_index.end()) continue;
          const std::uint32_t ra = root_of(parent, a), rb = root_of(parent, it->second);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }
  // Each cell's part, once; then the points per part.
  for (std::uint32_t c = 0; c < cells.size(); ++c) parent[c] = root_of(parent, c);
  std::vector<std::size_t> part_points(cells.size(), 0);
  for (std::int64_t c : point_cell)
    if (c >= 0) ++part_points[parent[std::size_t(c)]];
  const std::size_t largest = *std::max_element(part_points.begin(), part_points.end());
  const double needed = min_share * double(largest);
  for (std::size_t n : part_points) {
    stats.parts += n > 0 ? 1 : 0;
    stats.kept_parts += n > 0 && double(n) >= needed ? 1 : 0;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (point_cell[i] >= 0 && double(part_points[parent[std::size_t(point_cell[i])]]) >= needed) keep.push_back(std::uint32_t(i));
  }
  stats.dropped_points = points.size() - keep.size();
  return stats;
}

}  // namespace flyco::geometry
