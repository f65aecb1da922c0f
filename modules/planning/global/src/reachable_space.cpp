// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/reachable_space.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::planning {

bool ReachableSpace::passable(int x, int y, int z) const {
  const Eigen::Vector3f centre = grid_->cell_centre(x, y, z);
  if (centre.z() < options_.floor_height) return false;
  const float clearance = grid_->cell_clearance(x, y, z);
  if (clearance >= options_.safe_radius) return true;
  return clearance >= options_.min_radius && (centre - drone_).squaredNorm() <= options_.escape_distance * options_.escape_distance;
}

std::size_t ReachableSpace::index(int x, int y, int z) const {
  const Eigen::Vector3i& n = size_;
  return std::size_t(x) + std::size_t(n.x()) * (std::size_t(y) + std::size_t(n.y()) * std::size_t(z));
}

void ReachableSpace::visit(int x, int y, int z, std::uint16_t steps, bool observed_only) {
  const std::size_t i = index(x, y, z);
  if (steps_[i] != kUnreached || (observed_only && !grid_->cell_known(x, y, z)) || !passable(x, y, z)) return;
  steps_[i] = steps;
  queue_.push_back(std::uint32_t(i));
}

void ReachableSpace::fill(const topics::ClearanceGrid& grid, const Eigen::Vector3f& drone) {
  grid_ = &grid;
  origin_ = grid.origin();
  drone_ = drone;
  resolution_ = grid.resolution();
  size_ = grid.size();
  judged_ = false;
  reached_face_ = false;
  const Eigen::Vector3i n = grid.size();
  const auto cells = std::size_t(n.prod());
  steps_.assign(cells, kUnreached);
  if (queue_.capacity() < cells) queue_.reserve(cells);
  queue_.clear();
  Eigen::Vector3i start;
  if (!drone.allFinite() || !grid.cell_of(drone, start)) {
    grid_ = nullptr;
    return;
  }
  // The drone's own cell is where it is, whatever its clearance.
  const std::size_t s = index(start.x(), start.y(), start.z());
  steps_[s] = 0;
  queue_.push_back(std::uint32_t(s));
  bool safe_found = false, faces_seeded = false;
  std::size_t head = 0;
  for (;;) {
    for (; head < queue_.size(); ++head) {
      const std::uint32_t i = queue_[head];
      const int x = int(i % std::uint32_t(n.x()));
      const int y = int((i / std::uint32_t(n.x())) % std::uint32_t(n.y()));
      const int z = int(i / (std::uint32_t(n.x()) * std::uint32_t(n.y())));
      if (grid.cell_clearance(x, y, z) >= options_.safe_radius) safe_found = true;
      if (x == 0 || y == 0 || x == n.x() - 1 || y == n.y() - 1 || z == n.z() - 1) reached_face_ = true;
      const auto next = std::uint16_t(std::min<int>(steps_[i] + 1, kUnreached - 1));
      if (x > 0) visit(x - 1, y, z, next);
      if (x + 1 < n.x()) visit(x + 1, y, z, next);
      if (y > 0) visit(x, y - 1, z, next);
      if (y + 1 < n.y()) visit(x, y + 1, z, next);
      if (z > 0) visit(x, y, z - 1, next);
      if (z + 1 < n.z()) visit(x, y, z + 1, next);
    }
    if (!reached_face_ || faces_seeded) break;
    // Out of the box on one side, in again on any other: every passable observed cell of the
    // sides and the top joins, and the fill goes on from them.
    faces_seeded = true;
    for (int z = 0; z < n.z(); ++z)
      for (int y = 0; y < n.y(); ++y) {
        const bool whole_row = z == n.z() - 1 || y == 0 || y == n.y() - 1;
        for (int x = 0; x < n.x(); x += whole_row ? 1 : std::max(1, n.x() - 1)) {
          const float straight = (grid.cell_centre(x, y, z) - drone).norm() / resolution_;
          visit(x, y, z, std::uint16_t(std::min(straight, float(kUnreached - 1))), true);
        }
      }
  }
  judged_ = safe_found;
  grid_ = nullptr;
}

bool ReachableSpace::reachable(const Eigen::Vector3f& p) const {
  if (!judged_) return true;
  if (!p.allFinite()) return false;
  const Eigen::Vector3i& n = size_;
  const Eigen::Vector3f f = ((p - origin_) / resolution_).array().floor();
  if ((f.array() < 0.0F).any() || (f.array() >= n.cast<float>().array()).any()) return true;  // off the grid: unknown
  const Eigen::Vector3i c = f.cast<int>();
  std::uint16_t fewest = kUnreached;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
        if ((q.array() < 0).any() || (q.array() >= n.array()).any()) continue;
        fewest = std::min(fewest, steps_[index(q.x(), q.y(), q.z())]);
      }
  if (fewest == kUnreached) return false;
  const float longest = options_.detour_factor * (p - drone_).norm() + options_.detour_allowance;
  return float(fewest) * resolution_ <= longest;
}

}  // namespace flyco::planning
