// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/unseen_obstacles.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::mapping {
namespace {
constexpr std::size_t kMaxSeeds = std::size_t(1) << 17;  // a prediction's dense points and a floor under the drone
constexpr float kBodyBelow = 0.6F;  // m: in the drone's own column the floor starts no higher than this below it (it is there)

// A cell's coordinates in one word, 21 bits each (grids are a few hundred cells a side).
constexpr int kPackBits = 21;
constexpr std::uint64_t kPackMask = (std::uint64_t(1) << kPackBits) - 1;
std::uint64_t pack_cell(int x, int y, int z) {
  return std::uint64_t(x) | (std::uint64_t(y) << kPackBits) | (std::uint64_t(z) << (2 * kPackBits));
}
Eigen::Vector3i unpack_cell(std::uint64_t packed) {
  return {int(packed & kPackMask), int((packed >> kPackBits) & kPackMask), int(packed >> (2 * kPackBits))};
}

// Calls column(x, y, horizontal) for each column of `grid` within `radius` of the drone (m,
// horizontally) whose centre lies over `footprint`.
template <class Column>
void for_each_column_near(const Eigen::Vector3f& drone, const Eigen::AlignedBox2f& footprint, float radius,
                          const topics::ClearanceGrid& grid, Column&& column) {
  const float res = grid.resolution();
  const Eigen::Vector3f& origin = grid.origin();
  const Eigen::Vector3i& n = grid.size();
  const int reach = int(std::ceil(radius / res));
  const int cx = int(std::floor((drone.x() - origin.x()) / res)), cy = int(std::floor((drone.y() - origin.y()) / res));
  for (int y = std::max(0, cy - reach); y <= std::min(n.y() - 1, cy + reach); ++y)
    for (int x = std::max(0, cx - reach); x <= std::min(n.x() - 1, cx + reach); ++x) {
      const Eigen::Vector3f centre = grid.cell_centre(x, y, 0);
      const float horizontal = (centre.head<2>() - drone.head<2>()).norm();
      if (horizontal <= radius && footprint.contains(centre.head<2>())) column(x, y, horizontal);
    }
}
}  // namespace

void UnseenObstacles::begin(const topics::ClearanceGrid& grid) {
  const Eigen::Vector3i& n = grid.size();
  const std::size_t cells = std::size_t(n.x()) * std::size_t(n.y()) * std::size_t(n.z());
  if (nearest_.size() != cells) {
    nearest_.assign(cells, -1);
    queue_.reserve(cells);
    touched_.reserve(cells);
    seeds_.reserve(kMaxSeeds);
  }
  size_ = n;
  seeds_.clear();
  queue_.clear();
  touched_.clear();
  stats_ = {};
}

bool UnseenObstacles::seed(const Eigen::Vector3i& c, const Eigen::Vector3f& at) {
  const std::size_t i = cell_index(c.x(), c.y(), c.z());
  if (nearest_[i] >= 0 || seeds_.size() == kMaxSeeds) return false;  // one seed per cell is enough at the grid's resolution
  nearest_[i] = std::int32_t(seeds_.size());
  seeds_.push_back(at);
  queue_.push_back(pack_cell(c.x(), c.y(), c.z()));
  touched_.push_back(queue_.back());
  return true;
}

std::size_t UnseenObstacles::add_predicted(std::span<const Eigen::Vector3f> points, const topics::ClearanceGrid& grid) {
  std::size_t added = 0;
  for (const Eigen::Vector3f& p : points) {
    Eigen::Vector3i c;
    if (!p.allFinite() || !grid.cell_of(p, c) || grid.cell_known(c.x(), c.y(), c.z())) continue;
    added += seed(c, p) ? 1 : 0;
  }
  stats_.predicted_seeds += added;
  return added;
}

std::size_t UnseenObstacles::add_blind_floor(const Eigen::Vector3f& drone, const Eigen::AlignedBox2f& footprint, float ceiling,
                                             const topics::ClearanceGrid& grid) {
  if (!drone.allFinite() || footprint.isEmpty() || !std::isfinite(ceiling)) return 0;
  const float res = grid.resolution();
  const Eigen::Vector3f& origin = grid.origin();
  const float slope = std::tan(config_.lower_fov_deg * float(M_PI) / 180.0F);
  std::size_t added = 0;
  for_each_column_near(drone, footprint, config_.floor_radius, grid, [&](int x, int y, float horizontal) {
    // The lower edge of what the LiDAR sees from here, at this column's distance.
    const float edge = std::min({drone.z() - slope * horizontal, drone.z() - kBodyBelow, ceiling});
    int z = std::min(size_.z() - 1, int(std::floor((edge - origin.z()) / res)));
    int run = 0;
    for (; z >= 0; --z) {
      if (grid.cell_known(x, y, z)) {
        // An obstacle the map has: it knows what is below. Seen free: the column goes on.
        if (grid.clearance(grid.cell_centre(x, y, z)) < 0.5F * res) break;
        run = 0;
        continue;
      }
      if (++run < config_.floor_run) continue;
      const int top = z + config_.floor_run - 1;
      added += seed({x, y, top}, grid.cell_centre(x, y, top)) ? 1 : 0;
      break;
    }
  });
  stats_.floor_seeds += added;
  return added;
}

std::size_t UnseenObstacles::add_blind_ceiling(const Eigen::Vector3f& drone, const Eigen::AlignedBox2f& footprint, float top,
                                               const topics::ClearanceGrid& grid) {
  if (!drone.allFinite() || footprint.isEmpty() || !std::isfinite(top)) return 0;
  const float res = grid.resolution();
  const Eigen::Vector3f& origin = grid.origin();
  const float slope = std::tan(config_.upper_fov_deg * float(M_PI) / 180.0F);
  const int top_cell = std::min(size_.z() - 1, int(std::floor((top - origin.z()) / res)));
  std::size_t added = 0;
  for_each_column_near(drone, footprint, config_.floor_radius, grid, [&](int x, int y, float horizontal) {
    const float edge = std::max(drone.z() + slope * horizontal, drone.z() + config_.ceiling_above_body);
    int run = 0;
    for (int z = std::max(0, int(std::floor((edge - origin.z()) / res))); z <= top_cell; ++z) {
      const Eigen::Vector3f at = grid.cell_centre(x, y, z);
      if (grid.cell_known(x, y, z)) {
        if (grid.clearance(at) < 0.5F * res) break;  // the map has what is above
        run = 0;
        continue;
      }
      // Unseen, but with no mapped obstacle within the band: no wall here to jut out from.
      if (grid.clearance(at) > config_.ceiling_band) {
        run = 0;
        continue;
      }
      if (++run < config_.floor_run) continue;
      const int bottom = z - config_.floor_run + 1;
      added += seed({x, y, bottom}, grid.cell_centre(x, y, bottom)) ? 1 : 0;
      break;
    }
  });
  stats_.ceiling_seeds += added;
  return added;
}

void UnseenObstacles::lower(topics::ClearanceGrid& grid) {
  const Eigen::Vector3i n = size_;
  const float r2 = config_.radius * config_.radius;
  const auto distance2 = [&](int x, int y, int z, std::int32_t seed) {
    return (grid.cell_centre(x, y, z) - seeds_[std::size_t(seed)]).squaredNorm();
  };
  constexpr int kStep[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const Eigen::Vector3i at = unpack_cell(queue_[head]);
    const std::int32_t seed = nearest_[cell_index(at.x(), at.y(), at.z())];
    for (const auto& s : kStep) {
      const int a = at.x() + s[0], b = at.y() + s[1], d = at.z() + s[2];
      if (a < 0 || b < 0 || d < 0 || a >= n.x() || b >= n.y() || d >= n.z()) continue;
      const std::size_t m = cell_index(a, b, d);
      const float to_seed = distance2(a, b, d, seed);
      if (to_seed > r2) continue;
      if (nearest_[m] >= 0 && distance2(a, b, d, nearest_[m]) <= to_seed) continue;
      if (nearest_[m] < 0) touched_.push_back(pack_cell(a, b, d));
      nearest_[m] = seed;
      if (queue_.size() < queue_.capacity()) queue_.push_back(pack_cell(a, b, d));
    }
  }
  for (const std::uint64_t packed : touched_) {
    const Eigen::Vector3i at = unpack_cell(packed);
    std::int32_t& nearest = nearest_[cell_index(at.x(), at.y(), at.z())];
    grid.lower(at.x(), at.y(), at.z(), std::sqrt(distance2(at.x(), at.y(), at.z(), nearest)));
    nearest = -1;
  }
  stats_.lowered_cells = touched_.size();
  seeds_.clear();
  queue_.clear();
  touched_.clear();
}

std::size_t UnseenObstacles::apply(std::span<const Eigen::Vector3f> points, topics::ClearanceGrid& grid) {
  begin(grid);
  const std::size_t added = add_predicted(points, grid);
  lower(grid);
  return added;
}

}  // namespace flyco::mapping
