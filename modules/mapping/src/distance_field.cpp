// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/distance_field.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::mapping {
namespace {

constexpr int kNeighbours[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

bool DistanceField::VoxelQueue::push(const Voxel& v) {
  if (size_ == items_.size()) return false;
  std::size_t tail = head_ + size_;
  if (tail >= items_.size()) tail -= items_.size();
  items_[tail] = v;
  ++size_;
  return true;
}

bool DistanceField::VoxelQueue::pop(Voxel& v) {
  if (size_ == 0) return false;
  v = items_[head_];
  if (++head_ == items_.size()) head_ = 0;
  --size_;
  return true;
}

DistanceField::DistanceField(const OccupancyMap& map, DistanceFieldConfig config)
    : map_(map),
      config_(config),
      raise_queue_(config.queue_capacity),
      lower_queue_(config.queue_capacity),
      window_origin_(map.window_origin()) {
  max_voxels_ = std::min(config.max_distance / float(map.resolution()), 127.0F);
  config_.max_distance = max_voxels_ * float(map.resolution());
  offsets_.assign(map.slot_count(), Offset{});
}

// The map's window moved: the ring slots that now hold new space still carry the old space's
// offsets; they are the slots the map cleared itself.
void DistanceField::follow_window() {
  const Eigen::Vector3i wanted = map_.window_origin();
  map_.for_each_leaving_slot(window_origin_, wanted, [&](std::size_t i) { offsets_[i] = Offset{}; });
  window_origin_ = wanted;
}

// Raising: a neighbour whose obstacle is gone is reset and raises in turn; a neighbour with a
// valid obstacle is on the rim of the reset region and will lower it again.
void DistanceField::raise_around(const Voxel& v, DistanceUpdateStats& stats) {
  ++stats.raised;
  for (const auto& n : kNeighbours) {
    const int nx = v.x + n[0], ny = v.y + n[1], nz = v.z + n[2];
    if (!map_.contains(nx, ny, nz)) continue;
    Offset& on = offsets_[map_.slot(nx, ny, nz)];
    if (!has_obstacle(on)) continue;
    if (map_.occupied(nx + on.x, ny + on.y, nz + on.z)) {
      if (!lower_queue_.push({nx, ny, nz})) stats.queue_overflow = true;
    } else {
      on = Offset{};
      if (!raise_queue_.push({nx, ny, nz})) stats.queue_overflow = true;
    }
  }
}

// Lowering: offer this voxel's obstacle to every neighbour that has none nearer.
void DistanceField::lower_around(const Voxel& v, const Voxel& obstacle, DistanceUpdateStats& stats) {
  ++stats.lowered;
  const int limit = int(max_voxels_ * max_voxels_);
  for (const auto& n : kNeighbours) {
    const int nx = v.x + n[0], ny = v.y + n[1], nz = v.z + n[2];
    const int ox = obstacle.x - nx, oy = obstacle.y - ny, oz = obstacle.z - nz;
    const int d2 = ox * ox + oy * oy + oz * oz;
    if (d2 > limit || !map_.contains(nx, ny, nz)) continue;
    Offset& on = offsets_[map_.slot(nx, ny, nz)];
    // After the raising wave every offset in the window points at a real obstacle, except
    // ones that scrolled out of the window, which count as none.
    if (has_obstacle(on) && on.x * on.x + on.y * on.y + on.z * on.z <= d2 &&
        map_.contains(nx + on.x, ny + on.y, nz + on.z))
      continue;
    on = {static_cast<std::int8_t>(ox), static_cast<std::int8_t>(oy), static_cast<std::int8_t>(oz), 0};
    if (!lower_queue_.push({nx, ny, nz})) stats.queue_overflow = true;
  }
}

DistanceUpdateStats DistanceField::update() {
  DistanceUpdateStats stats;
  if (map_.window_origin() != window_origin_) follow_window();
  for (const Eigen::Vector3i& v : map_.changed_voxels()) {
    if (!map_.contains(v)) continue;
    Offset& o = offsets_[map_.slot(v)];
    const bool pushed = map_.occupied(v) ? (o = {0, 0, 0, 0}, lower_queue_.push({v.x(), v.y(), v.z()}))
                                         : (o = Offset{}, raise_queue_.push({v.x(), v.y(), v.z()}));
    if (!pushed) stats.queue_overflow = true;
  }
  Voxel v;
  while (raise_queue_.pop(v)) raise_around(v, stats);
  while (lower_queue_.pop(v)) {
    const Offset& here = offsets_[map_.slot(v.x, v.y, v.z)];
    if (!has_obstacle(here)) continue;
    lower_around(v, {v.x + here.x, v.y + here.y, v.z + here.z}, stats);
  }
  return stats;
}

float DistanceField::voxel_distance(const Eigen::Vector3i& v) const {
  if (!map_.contains(v)) return config_.max_distance;
  const Offset& o = offsets_[map_.slot(v)];
  if (!has_obstacle(o)) return config_.max_distance;
  const Eigen::Vector3i off(o.x, o.y, o.z);
  // Checked lazily: an obstacle that scrolled out of the window, or was cleared by a scan whose
  // update() has not run yet, reads as none.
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
