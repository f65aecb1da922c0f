// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/cell_thinner.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace flyco::planning {
namespace {

// 21 bits a coordinate: cells of 0.25 m reach 262 km either way of the origin. Farther points
// are clamped onto the outermost cells (a float beyond the integer range would not convert).
std::uint64_t cell_key(const Eigen::Vector3f& p, float cell) {
  constexpr float kReach = float(1 << 20);
  const auto field = [cell](float v) {
    const float c = std::clamp(std::floor(v / cell), -kReach, kReach - 1.0F);
    return std::uint64_t(std::int64_t(c) + (std::int64_t(1) << 20));
  };
  return field(p.x()) | (field(p.y()) << 21) | (field(p.z()) << 42);
}

}  // namespace

void CellThinner::thin(std::span<const Eigen::Vector3f> points, std::vector<Eigen::Vector3f>& out) {
  out.clear();
  if (!(cell_ > 0)) {
    for (const auto& p : points)
      if (p.allFinite()) out.push_back(p);
    return;
  }
  // At most half full, so that probes stay short.
  const std::size_t wanted = std::bit_ceil(std::max<std::size_t>(2 * points.size(), 16));
  if (slots_.size() < wanted) slots_.resize(wanted);
  std::fill(slots_.begin(), slots_.end(), 0);
  const std::size_t mask = slots_.size() - 1;
  const int shift = 64 - std::countr_zero(slots_.size());
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const std::uint64_t stored = cell_key(p, cell_) + 1;
    // Fibonacci hashing: the top bits of the key times 2^64 / golden ratio.
    std::size_t slot = std::size_t((stored * 0x9E3779B97F4A7C15ULL) >> shift);
    while (slots_[slot] != 0 && slots_[slot] != stored) slot = (slot + 1) & mask;
    if (slots_[slot] == stored) continue;  // the cell has its point
    slots_[slot] = stored;
    out.push_back(p);
  }
}

}  // namespace flyco::planning
