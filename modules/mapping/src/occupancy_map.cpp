// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/occupancy_map.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <string>

namespace flyco::mapping {
namespace {

bool power_of_two_at_least_8(int n) { return n >= 8 && std::has_single_bit(unsigned(n)); }

}  // namespace

platform::Status validate(const OccupancyMapConfig& c) {
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!power_of_two_at_least_8(c.size_voxels[a]))
      return platform::Status::error("occupancy map: size_voxels." + std::string(axes[a]) + " = " +
                                     std::to_string(c.size_voxels[a]) + " must be a power of two >= 8");
  }
  if (!(c.resolution > 0.0 && std::isfinite(c.resolution)))
    return platform::Status::error("occupancy map: resolution must be a positive number of metres");
  if (!(c.log_odds_hit > 0.0F) || !(c.log_odds_miss < 0.0F))
    return platform::Status::error("occupancy map: log_odds_hit must be > 0 and log_odds_miss < 0");
  if (!(c.log_odds_min < c.occupied_threshold && c.occupied_threshold < c.log_odds_max) ||
      c.log_odds_min < -6.3F || c.log_odds_max > 6.3F)
    return platform::Status::error(
        "occupancy map: need -6.3 <= log_odds_min < occupied_threshold < log_odds_max <= 6.3");
  if (!(c.max_hit_range > 0.0F) || !(c.max_clear_range > 0.0F) || !(c.min_ray_length >= 0.0F))
    return platform::Status::error("occupancy map: ranges must be positive");
  return platform::Status::ok();
}

OccupancyMap::OccupancyMap(OccupancyMapConfig config) : config_(config) {
  assert(validate(config).is_ok());
  int brick_bits[3];
  for (int a = 0; a < 3; ++a) {
    brick_bits[a] = std::countr_zero(unsigned(config_.size_voxels[a])) - kBrickBits;
  }
  brick_shift_ = {brick_bits[0], brick_bits[0] + brick_bits[1]};
  const int outer_shift[3] = {3 * kBrickBits, 3 * kBrickBits + brick_shift_[0], 3 * kBrickBits + brick_shift_[1]};
  for (std::size_t a = 0; a < 3; ++a)
    axis_[a] = {unsigned(config_.size_voxels[int(a)]) - 1, outer_shift[a], int(a) * kBrickBits, 0, unsigned(config_.size_voxels[int(a)])};
  const std::size_t n = std::size_t(config_.size_voxels.x()) * config_.size_voxels.y() * config_.size_voxels.z();
  log_odds_.assign(n, kNeverSeen);
  bits_.assign((n + 63) / 64, VoxelBits{});
  dirty_bricks_.assign(((n >> (3 * kBrickBits)) + 63) / 64, 0);
  target_votes_.assign(n, 0);
  other_votes_.assign(n, 0);
  changed_.reserve(1 << 16);
  origin_ = -config_.size_voxels / 2;
  for (std::size_t a = 0; a < 3; ++a) axis_[a].origin = origin_[int(a)];
  hit_delta_ = quantise(config_.log_odds_hit);
  miss_delta_ = quantise(config_.log_odds_miss);
  min_ = quantise(config_.log_odds_min);
  max_ = quantise(config_.log_odds_max);
  threshold_ = quantise(config_.occupied_threshold);
}

std::int8_t OccupancyMap::quantise(float log_odds) {
  return static_cast<std::int8_t>(std::clamp(std::lround(log_odds * kScale), -127L, 127L));
}

Eigen::Vector3i OccupancyMap::voxel_of(const Eigen::Vector3f& p) const {
  const float inv = float(1.0 / config_.resolution);
  return {int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv))};
}

bool OccupancyMap::recenter(const Eigen::Vector3f& center) {
  const Eigen::Vector3i wanted = voxel_of(center) - config_.size_voxels / 2;
  if (wanted == origin_) return false;
  for_each_leaving_slot(origin_, wanted, [&](std::size_t i) {
    log_odds_[i] = kNeverSeen;
    bits_[i >> 6].saturated_free &= ~(std::uint64_t{1} << (i & 63));
    target_votes_[i] = other_votes_[i] = 0;
  });
  origin_ = wanted;
  for (std::size_t a = 0; a < 3; ++a) axis_[a].origin = wanted[int(a)];
  return true;
}

void OccupancyMap::record_flip(bool now_occupied, const Eigen::Vector3i& v, IntegrationStats& stats) {
  if (now_occupied) {
    ++stats.became_occupied;
  } else {
    ++stats.became_free;
  }
  if (changed_.size() < changed_.capacity()) {
    changed_.push_back(v);
  } else {
    stats.changes_truncated = true;
  }
}

void OccupancyMap::observe_hit(std::size_t i, const Eigen::Vector3i& v, IntegrationStats& stats) {
  VoxelBits& bits = bits_[i >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (i & 63);
  if (bits.touched & bit) return;
  bits.touched |= bit;
  bits.saturated_free &= ~bit;
  dirty_bricks_[i >> 15] |= std::uint64_t{1} << ((i >> 9) & 63);
  ++stats.hits;
  std::int8_t& lo = log_odds_[i];
  const bool was_occupied = lo != kNeverSeen && lo > threshold_;
  lo = static_cast<std::int8_t>(std::min<int>((lo == kNeverSeen ? 0 : lo) + hit_delta_, max_));
  if (!was_occupied && lo > threshold_) record_flip(true, v, stats);
}

inline bool OccupancyMap::observe_miss(std::size_t i, IntegrationStats& stats) {
  VoxelBits& bits = bits_[i >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (i & 63);
  if (bits.touched & bit) return false;
  bits.touched |= bit;
  ++stats.misses;
  if (bits.saturated_free & bit) return false;
  dirty_bricks_[i >> 15] |= std::uint64_t{1} << ((i >> 9) & 63);
  std::int8_t& lo = log_odds_[i];
  const bool was_occupied = lo != kNeverSeen && lo > threshold_;
  lo = static_cast<std::int8_t>(std::max<int>((lo == kNeverSeen ? 0 : lo) + miss_delta_, min_));
  if (lo == min_) bits.saturated_free |= bit;
  return was_occupied && lo <= threshold_;
}

// Free space along one ray, from the origin's voxel towards `end`'s: one voxel per slab of the
// ray's major axis, the one the ray crosses at the slab's mid-plane (a 26-connected line, as
// Bresenham's). The face-connected walk of Amanatides and Woo visits up to 1.7 times as many
// voxels and picks its axis with a branch that cannot be predicted; this walk is two additions
// per voxel. The voxels it leaves out are ones the ray only clips at an edge or a corner, so
// the space it marks free is a subset of the space the ray really crossed.
//
// When the segment ends at the ray's return, its last slab is left alone altogether: the voxel
// there that the line would pick can be a neighbour of the hit voxel on the same surface.
//
// A voxel's slot is a sum of one term per axis (see slot()), so the walk keeps the major and
// the two minor coordinates in plain scalars and never indexes a vector by the ray's axis:
// indexed stores reloaded on the next step chained every step through memory.
void OccupancyMap::carve(const Eigen::Vector3f& origin, const Eigen::Vector3f& end, bool stop_before_end,
                         IntegrationStats& stats) {
  const double inv = 1.0 / config_.resolution;
  const Eigen::Vector3d o = origin.cast<double>() * inv, e = end.cast<double>() * inv;  // voxel units
  const Eigen::Vector3d d = e - o;
  int m = 0;
  if (std::abs(d.y()) > std::abs(d[m])) m = 1;
  if (std::abs(d.z()) > std::abs(d[m])) m = 2;
  const int a1 = (m + 1) % 3, a2 = (m + 2) % 3;
  const Eigen::Vector3i start = voxel_of(origin);
  const int last = int(std::floor(e[m]));
  const int step = last >= start[m] ? 1 : -1;
  const int slabs = std::abs(last - start[m]) + (stop_before_end ? 0 : 1);
  if (slabs <= 0) return;
  stats.walked += std::uint32_t(slabs);
  const bool inside = contains(start) && contains(voxel_of(end));  // a box holds the whole segment
  const AxisLayout& lm = axis_[std::size_t(m)];
  const AxisLayout& l1 = axis_[std::size_t(a1)];
  const AxisLayout& l2 = axis_[std::size_t(a2)];
  // Minor coordinates at the mid-plane of each slab, in voxel units, floored by truncating
  // after a large positive shift (exact in double for any map within ~100 km).
  constexpr double kShift = 1 << 20;
  const double slope1 = d[m] != 0 ? d[a1] / d[m] : 0.0, slope2 = d[m] != 0 ? d[a2] / d[m] : 0.0;
  const double along = double(start[m] + step) + 0.5 - o[m];  // signed, from the origin along m
  double c1 = o[a1] + along * slope1 + kShift, c2 = o[a2] + along * slope2 + kShift;
  const double inc1 = step * slope1, inc2 = step * slope2;
  int im = start[m], j1 = start[a1], j2 = start[a2];  // the origin's own voxel first
  for (int k = 0; k < slabs; ++k) {
    if (inside || (lm.contains(im) && l1.contains(j1) && l2.contains(j2))) {
      if (observe_miss(lm.part(im) | l1.part(j1) | l2.part(j2), stats)) {
        Eigen::Vector3i v;
        v[m] = im;
        v[a1] = j1;
        v[a2] = j2;
        record_flip(false, v, stats);
      }
    }
    im += step;
    j1 = int(c1) - int(kShift);
    j2 = int(c2) - int(kShift);
    c1 += inc1;
    c2 += inc2;
  }
}

IntegrationStats OccupancyMap::integrate(std::span<const LabeledPoint> points, const Eigen::Vector3f& origin) {
  IntegrationStats stats;
  changed_.clear();
  for (VoxelBits& b : bits_) b.touched = 0;  // 1 MB for the default window
  if (!origin.allFinite()) {
    stats.points = stats.rejected = std::uint32_t(points.size());
    return stats;
  }
  // Pass 1: endpoints. Hits first, so a ray passing through a voxel that another point hit in
  // this scan leaves it occupied (thin structures would otherwise be erased by grazing rays).
  for (const LabeledPoint& pt : points) {
    ++stats.points;
    if (!pt.position.allFinite()) {
      ++stats.rejected;
      continue;
    }
    const float range = (pt.position - origin).norm();
    if (range < config_.min_ray_length || range > config_.max_hit_range) continue;
    const Eigen::Vector3i v = voxel_of(pt.position);
    if (!contains(v)) {
      ++stats.outside;
      continue;
    }
    const std::size_t i = slot(v);
    if (pt.label == PointLabel::kTarget && target_votes_[i] < 255) ++target_votes_[i];
    if (pt.label == PointLabel::kNonTarget && other_votes_[i] < 255) ++other_votes_[i];
    observe_hit(i, v, stats);
  }
  // Pass 2: free space along every ray up to the voxel before its return, at most
  // max_clear_range from the sensor.
  for (const LabeledPoint& pt : points) {
    if (!pt.position.allFinite()) continue;
    const Eigen::Vector3f d = pt.position - origin;
    const float range = d.norm();
    if (range < config_.min_ray_length) continue;
    if (range <= config_.max_clear_range) {
      carve(origin, pt.position, range <= config_.max_hit_range, stats);
    } else {
      carve(origin, origin + d * (config_.max_clear_range / range), false, stats);
    }
  }
  return stats;
}

VoxelState OccupancyMap::voxel_state(const Eigen::Vector3i& v) const {
  if (!contains(v)) return VoxelState::kUnknown;
  const std::int8_t lo = log_odds_[slot(v)];
  if (lo == kNeverSeen) return VoxelState::kUnknown;
  return lo > threshold_ ? VoxelState::kOccupied : VoxelState::kFree;
}

float OccupancyMap::target_share(const Eigen::Vector3f& p) const {
  const Eigen::Vector3i v = voxel_of(p);
  if (!contains(v)) return -1.0F;
  const std::size_t i = slot(v);
  const int total = target_votes_[i] + other_votes_[i];
  return total == 0 ? -1.0F : float(target_votes_[i]) / float(total);
}

}  // namespace flyco::mapping
