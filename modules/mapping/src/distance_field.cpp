// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/distance_field.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::mapping {
namespace {

// Calls visit(x, y, z) for the 26 neighbours of (x, y, z) that lie in the map's window.
template <class Visit>
void for_each_neighbour(const OccupancyMap& map, int x, int y, int z, Visit&& visit) {
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx | dy | dz) == 0) continue;
        const int nx = x + dx, ny = y + dy, nz = z + dz;
        if (map.contains(nx, ny, nz)) visit(nx, ny, nz);
      }
}

}  // namespace

DistanceField::DistanceField(const OccupancyMap& map, DistanceFieldConfig config)
    : map_(map), config_(config) {
  max_voxels_ = std::min(config.max_distance / float(map.resolution()), 127.0F);
  config_.max_distance = max_voxels_ * float(map.resolution());
  offsets_.assign(map.slot_count(), Offset{});
  queue_.resize(config.queue_capacity);
}

void DistanceField::push(int x, int y, int z, DistanceUpdateStats& stats) {
  if (size_ == queue_.size()) {
    stats.queue_overflow = true;
    return;
  }
  std::size_t tail = head_ + size_;
  if (tail >= queue_.size()) tail -= queue_.size();
  queue_[tail] = {x, y, z};
  ++size_;
}

// Raising: neighbours whose obstacle is gone are reset and raise in turn; neighbours with a
// valid obstacle are queued so that they lower the reset region again.
void DistanceField::raise_around(const Voxel& v, DistanceUpdateStats& stats) {
  ++stats.raised;
  for_each_neighbour(map_, v.x, v.y, v.z, [&](int nx, int ny, int nz) {
    Offset& on = offsets_[map_.slot(nx, ny, nz)];
    if (!has_obstacle(on) || on.raise) return;
    if (!map_.occupied(nx + on.x, ny + on.y, nz + on.z)) {
      on = Offset{};
      on.raise = 1;
    }
    push(nx, ny, nz, stats);
  });
}

// Lowering: offer this voxel's obstacle to every neighbour that has none nearer.
void DistanceField::lower_around(const Voxel& v, const Voxel& obstacle, DistanceUpdateStats& stats) {
  ++stats.lowered;
  const int limit = int(max_voxels_ * max_voxels_);
  for_each_neighbour(map_, v.x, v.y, v.z, [&](int nx, int ny, int nz) {
    const int ox = obstacle.x - nx, oy = obstacle.y - ny, oz = obstacle.z - nz;
    const int d2 = ox * ox + oy * oy + oz * oz;
    if (d2 > limit) return;
    Offset& on = offsets_[map_.slot(nx, ny, nz)];
    if (on.raise) return;
    if (has_obstacle(on)) {
      const int c2 = on.x * on.x + on.y * on.y + on.z * on.z;
      if (c2 <= d2 && map_.occupied(nx + on.x, ny + on.y, nz + on.z)) return;
    }
    on = {static_cast<std::int8_t>(ox), static_cast<std::int8_t>(oy), static_cast<std::int8_t>(oz), 0};
    push(nx, ny, nz, stats);
  });
}

DistanceUpdateStats DistanceField::update() {
  DistanceUpdateStats stats;
  for (const Eigen::Vector3i& v : map_.changed_voxels()) {
    if (!map_.contains(v.x(), v.y(), v.z())) continue;
    Offset& o = offsets_[map_.slot(v.x(), v.y(), v.z())];
    if (map_.occupied(v.x(), v.y(), v.z())) {
      o = {0, 0, 0, 0};  // an obstacle is its own closest obstacle
    } else {
      o = Offset{};  // it was an obstacle: everything that pointed at it must be raised
      o.raise = 1;
    }
    push(v.x(), v.y(), v.z(), stats);
  }
  while (size_ > 0) {
    const Voxel v = queue_[head_];
    if (++head_ == queue_.size()) head_ = 0;
    --size_;
    Offset& here = offsets_[map_.slot(v.x, v.y, v.z)];
    if (here.raise) {
      here.raise = 0;
      raise_around(v, stats);
      continue;
    }
    if (!has_obstacle(here)) continue;
    const Voxel obstacle{v.x + here.x, v.y + here.y, v.z + here.z};
    if (!map_.occupied(obstacle.x, obstacle.y, obstacle.z)) continue;  // stale; a raise will come
    lower_around(v, obstacle, stats);
  }
  return stats;
}

float DistanceField::voxel_distance(const Eigen::Vector3i& v) const {
  if (!map_.contains(v)) return config_.max_distance;
  const Offset& o = offsets_[map_.slot(v)];
  if (!has_obstacle(o)) return config_.max_distance;
  const Eigen::Vector3i off(o.x, o.y, o.z);
  // Checked lazily: an obstacle that scrolled out of the window or vanished reads as none.
  if (!map_.occupied(v + off)) return config_.max_distance;
  return std::min(config_.max_distance, std::sqrt(float(off.squaredNorm())) * float(map_.resolution()));
}

float DistanceField::distance(const Eigen::Vector3f& p) const { return voxel_distance(map_.voxel_of(p)); }

float DistanceField::distance_and_gradient(const Eigen::Vector3f& p, Eigen::Vector3f& gradient) const {
  const Eigen::Vector3i v = map_.voxel_of(p);
  const float two_res = 2.0F * float(map_.resolution());
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3i plus = v, minus = v;
    plus[a] += 1;
    minus[a] -= 1;
    gradient[a] = (voxel_distance(plus) - voxel_distance(minus)) / two_res;
  }
  return voxel_distance(v);
}

}  // namespace flyco::mapping
