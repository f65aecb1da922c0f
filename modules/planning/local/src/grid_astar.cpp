// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace flyco::planning {
namespace {

constexpr float kMinEscapeClearance = 0.05F;  // m: inside an obstacle nothing is passable

enum : std::uint8_t { kUnseen = 0, kOpen = 1, kClosed = 2, kBlocked = 3 };

std::string show(const Eigen::Vector3f& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", double(p.x()), double(p.y()), double(p.z()));
  return buf;
}

}  // namespace

GridAstar::GridAstar(AstarOptions options) : options_(options) {
  g_.assign(options_.max_cells, std::numeric_limits<float>::infinity());
  parent_.assign(options_.max_cells, 0);
  state_.assign(options_.max_cells, kUnseen);
  heap_.reserve(1 << 16);
  touched_.reserve(1 << 16);
  raw_.reserve(1 << 12);
}

bool GridAstar::passable(const LocalMap& map, const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
  if (!p.allFinite()) return false;
  if (!options_.unknown_is_free && !map.known(p)) return false;
  const float clearance = map.clearance(p);
  if (clearance >= options_.safe_radius) return true;
  const float escape = options_.escape_distance * options_.escape_distance;
  if (clearance >= options_.min_radius) return (p - a).squaredNorm() <= escape || (p - b).squaredNorm() <= escape;
  // Closer than the drone radius: only next to `a` (where the search starts), and no closer than
  // `a` itself is. A drone the map (or the predicted surface standing in for what the map has
  // not seen) shows nearer than its radius must still find its way out, not hover there until
  // the planner-failure failsafe lands it.
  constexpr float kTolerance = 0.02F;  // m, the grid's interpolation
  return (p - a).squaredNorm() <= escape && clearance >= std::max(kMinEscapeClearance, map.clearance(a) - kTolerance);
}

bool GridAstar::segment_free(const LocalMap& map, const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
  return segment_clear(map, a, b, a, b);
}

bool GridAstar::segment_clear(const LocalMap& map, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& from,
                              const Eigen::Vector3f& to) const {
  const float length = (b - a).norm();
  const int steps = std::max(1, int(std::ceil(length / (0.5F * options_.resolution))));
  for (int s = 0; s <= steps; ++s)
    if (!passable(map, a + (b - a) * (float(s) / float(steps)), from, to)) return false;
  return true;
}

platform::Status GridAstar::search(const LocalMap& map, const Eigen::Vector3f& start, const Eigen::Vector3f& goal,
                                   std::vector<Eigen::Vector3f>& path) {
  path.clear();
  expanded_ = 0;
  if (!start.allFinite() || !goal.allFinite()) return platform::Status::error("astar: start or goal is not finite");
  if (!passable(map, start, start, goal)) return platform::Status::error("astar: start " + show(start) + " is not in free space");
  if (!passable(map, goal, start, goal)) return platform::Status::error("astar: goal " + show(goal) + " is not in free space");
  const float res = options_.resolution;
  const Eigen::Vector3f lo = start.cwiseMin(goal) - Eigen::Vector3f::Constant(options_.box_margin);
  const Eigen::Vector3f span = (start.cwiseMax(goal) - start.cwiseMin(goal)) + Eigen::Vector3f::Constant(2 * options_.box_margin);
  const Eigen::Vector3i n = (span / res).array().ceil().cast<int>() + 1;
  const std::size_t cells = std::size_t(n.x()) * std::size_t(n.y()) * std::size_t(n.z());
  if (cells > options_.max_cells)
    return platform::Status::error("astar: the search box of " + std::to_string(cells) + " cells exceeds " +
                                   std::to_string(options_.max_cells) + " (start and goal too far apart)");
  auto index = [&](const Eigen::Vector3i& c) { return std::uint32_t(c.x() + n.x() * (c.y() + n.y() * c.z())); };
  auto cell_of = [&](const Eigen::Vector3f& p) { return Eigen::Vector3i(((p - lo) / res).array().round().cast<int>()); };
  auto centre = [&](std::uint32_t i) {
    const int x = int(i % std::uint32_t(n.x())), y = int((i / std::uint32_t(n.x())) % std::uint32_t(n.y())),
              z = int(i / (std::uint32_t(n.x()) * std::uint32_t(n.y())));
    return Eigen::Vector3f(lo + res * Eigen::Vector3f(float(x), float(y), float(z)));
  };
  const std::uint32_t s = index(cell_of(start)), g = index(cell_of(goal));
  const Eigen::Vector3f goal_centre = centre(g);
  auto heuristic = [&](const Eigen::Vector3f& p) { return 1.001F * (p - goal_centre).norm(); };
  auto touch = [&](std::uint32_t i) {
    if (state_[i] == kUnseen && g_[i] == std::numeric_limits<float>::infinity()) touched_.push_back(i);
  };
  heap_.clear();
  touch(s);
  g_[s] = 0;
  state_[s] = kOpen;
  heap_.push_back({-heuristic(centre(s)), s});
  bool found = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end());
    const std::uint32_t u = heap_.back().second;
    heap_.pop_back();
    if (state_[u] == kClosed) continue;
    state_[u] = kClosed;
    ++expanded_;
    if (u == g) {
      found = true;
      break;
    }
    const int ux = int(u % std::uint32_t(n.x())), uy = int((u / std::uint32_t(n.x())) % std::uint32_t(n.y())),
              uz = int(u / (std::uint32_t(n.x()) * std::uint32_t(n.y())));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int x = ux + dx, y = uy + dy, z = uz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= n.x() || y >= n.y() || z >= n.z()) continue;
          const std::uint32_t v = index({x, y, z});
          if (state_[v] == kClosed || state_[v] == kBlocked) continue;
          const Eigen::Vector3f pv = centre(v);
          if (state_[v] == kUnseen) {
            touch(v);
            if (v != g && !passable(map, pv, start, goal)) {
              state_[v] = kBlocked;
              continue;
            }
          }
          const float cost = g_[u] + res * std::sqrt(float(dx * dx + dy * dy + dz * dz));
          if (cost < g_[v]) {
            g_[v] = cost;
            parent_[v] = u;
            state_[v] = kOpen;
            heap_.push_back({-(cost + heuristic(pv)), v});
            std::push_heap(heap_.begin(), heap_.end());
          }
        }
  }
  if (found) {
    raw_.clear();
    for (std::uint32_t v = g; v != s; v = parent_[v]) raw_.push_back(centre(v));
    raw_.push_back(centre(s));
    std::reverse(raw_.begin(), raw_.end());
    raw_.front() = start;
    raw_.back() = goal;
    // Shorten by line of sight: from each kept point, the farthest later point in free sight.
    path.push_back(start);
    std::size_t at = 0;
    while (at + 1 < raw_.size()) {
      std::size_t next = at + 1;
      for (std::size_t j = raw_.size() - 1; j > at + 1; --j)
        if (segment_clear(map, raw_[at], raw_[j], start, goal)) {
          next = j;
          break;
        }
      path.push_back(raw_[next]);
      at = next;
    }
  }
  // Leave the buffers clean for the next search, touching only what this one touched.
  for (std::uint32_t i : touched_) {
    g_[i] = std::numeric_limits<float>::infinity();
    state_[i] = kUnseen;
  }
  touched_.clear();
  if (!found)
    return platform::Status::error("astar: no free path from " + show(start) + " to " + show(goal) + " within " +
                                   std::to_string(options_.box_margin) + " m of their box (" + std::to_string(expanded_) +
                                   " cells expanded)");
  return platform::Status::ok();
}

}  // namespace flyco::planning
