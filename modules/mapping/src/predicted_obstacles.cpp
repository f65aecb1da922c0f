// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/predicted_obstacles.hpp"

#include <cmath>

namespace flyco::mapping {
namespace {
constexpr std::size_t kMaxSeeds = 65536;  // a prediction's dense points at most
}  // namespace

std::size_t PredictedObstacles::apply(std::span<const Eigen::Vector3f> points, topics::ClearanceGrid& grid) {
  const Eigen::Vector3i n = grid.size();
  const std::size_t cells = std::size_t(n.x()) * std::size_t(n.y()) * std::size_t(n.z());
  if (nearest_.size() != cells) {
    nearest_.assign(cells, -1);
    queue_.reserve(cells);
    touched_.reserve(cells);
    seeds_.reserve(kMaxSeeds);
  }
  const auto index = [&](int x, int y, int z) { return std::uint32_t(x + n.x() * (y + n.y() * z)); };
  seeds_.clear();
  queue_.clear();
  touched_.clear();
  for (const Eigen::Vector3f& p : points) {
    Eigen::Vector3i c;
    if (!p.allFinite() || !grid.cell_of(p, c) || grid.cell_known(c.x(), c.y(), c.z())) continue;
    const std::uint32_t i = index(c.x(), c.y(), c.z());
    if (nearest_[i] >= 0 || seeds_.size() == kMaxSeeds) continue;  // one seed per cell is enough at the grid's resolution
    nearest_[i] = std::int32_t(seeds_.size());
    seeds_.push_back(p);
    queue_.push_back(i);
    touched_.push_back(i);
  }
  const float r2 = config_.radius * config_.radius;
  const auto coords = [&](std::uint32_t cell) {
    return Eigen::Vector3i(int(cell % std::uint32_t(n.x())), int((cell / std::uint32_t(n.x())) % std::uint32_t(n.y())),
                           int(cell / (std::uint32_t(n.x()) * std::uint32_t(n.y()))));
  };
  const auto distance2 = [&](std::uint32_t cell, std::int32_t seed) {
    const Eigen::Vector3i c = coords(cell);
    return (grid.cell_centre(c.x(), c.y(), c.z()) - seeds_[std::size_t(seed)]).squaredNorm();
  };
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const std::uint32_t c = queue_[head];
    const std::int32_t seed = nearest_[c];
    const Eigen::Vector3i at = coords(c);
    const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& s : step) {
      const int a = at.x() + s[0], b = at.y() + s[1], d = at.z() + s[2];
      if (a < 0 || b < 0 || d < 0 || a >= n.x() || b >= n.y() || d >= n.z()) continue;
      const std::uint32_t m = index(a, b, d);
      const float to_seed = distance2(m, seed);
      if (to_seed > r2) continue;
      if (nearest_[m] >= 0 && distance2(m, nearest_[m]) <= to_seed) continue;
      if (nearest_[m] < 0) touched_.push_back(m);
      nearest_[m] = seed;
      if (queue_.size() < queue_.capacity()) queue_.push_back(m);
    }
  }
  for (const std::uint32_t c : touched_) {
    const Eigen::Vector3i at = coords(c);
    grid.lower(at.x(), at.y(), at.z(), std::sqrt(distance2(c, nearest_[c])));
    nearest_[c] = -1;
  }
  return seeds_.size();
}

}  // namespace flyco::mapping
