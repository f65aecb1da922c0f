// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/occupancy_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace flyco::mapping {
namespace {

constexpr float kScale = 20.0F;          // log-odds are stored in twentieths
constexpr std::int8_t kNeverSeen = -128;

int floor_mod(int a, int n) {
  const int r = a % n;
  return r < 0 ? r + n : r;
}

}  // namespace

OccupancyMap::OccupancyMap(OccupancyMapConfig config) : config_(config) {
  // The brick layout needs whole bricks along every axis: round the window up.
  for (int a = 0; a < 3; ++a) {
    config_.size_voxels[a] = ((std::max(config_.size_voxels[a], 8) + kBrickMask) >> kBrickBits) << kBrickBits;
    bricks_[std::size_t(a)] = std::size_t(config_.size_voxels[a] >> kBrickBits);
  }
  const std::size_t n = std::size_t(config_.size_voxels.x()) * config_.size_voxels.y() * config_.size_voxels.z();
  log_odds_.assign(n, kNeverSeen);
  touched_.assign((n + 63) / 64, 0);
  saturated_free_.assign((n + 63) / 64, 0);
  target_votes_.assign(n, 0);
  other_votes_.assign(n, 0);
  changed_.reserve(1 << 16);
  origin_ = -config_.size_voxels / 2;
  hit_delta_ = quantise(config_.log_odds_hit);
  miss_delta_ = quantise(config_.log_odds_miss);
  min_ = quantise(config_.log_odds_min);
  max_ = quantise(config_.log_odds_max);
  threshold_ = quantise(config_.occupied_threshold);
}

std::int8_t OccupancyMap::quantise(float log_odds) {
  return static_cast<std::int8_t>(std::clamp(std::lround(log_odds * kScale), -127L, 127L));
}

Eigen::Vector3i OccupancyMap::to_voxel(const Eigen::Vector3f& p) const {
  const float inv = float(1.0 / config_.resolution);
  return {int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv))};
}

bool OccupancyMap::in_window(const Eigen::Vector3i& v) const {
  const Eigen::Vector3i d = v - origin_;
  return d.x() >= 0 && d.y() >= 0 && d.z() >= 0 && d.x() < config_.size_voxels.x() &&
         d.y() < config_.size_voxels.y() && d.z() < config_.size_voxels.z();
}

bool OccupancyMap::in_window(const Eigen::Vector3f& p) const { return in_window(to_voxel(p)); }

std::size_t OccupancyMap::index(const Eigen::Vector3i& v) const {
  const auto& s = config_.size_voxels;
  return index_of_ring({floor_mod(v.x(), s.x()), floor_mod(v.y(), s.y()), floor_mod(v.z(), s.z())});
}

void OccupancyMap::recenter(const Eigen::Vector3f& center) {
  const Eigen::Vector3i wanted = to_voxel(center) - config_.size_voxels / 2;
  if (wanted == origin_) return;
  const auto& s = config_.size_voxels;
  // Forget the voxels of the old window that the new one does not contain. A ring cell keeps
  // the same storage for every global voxel congruent to it, so a cell must be cleared when the
  // global voxel it held leaves the window.
  for (int axis = 0; axis < 3; ++axis) {
    const int shift = wanted[axis] - origin_[axis];
    if (shift == 0) continue;
    const int count = std::min(std::abs(shift), s[axis]);
    for (int k = 0; k < count; ++k) {
      // Global coordinate along `axis` that leaves the window.
      const int leaving = shift > 0 ? origin_[axis] + k : origin_[axis] + s[axis] - 1 - k;
      const int ring = floor_mod(leaving, s[axis]);
      for (int a = 0; a < s[(axis + 1) % 3]; ++a) {
        for (int b = 0; b < s[(axis + 2) % 3]; ++b) {
          std::array<int, 3> r{};
          r[std::size_t(axis)] = ring;
          r[std::size_t((axis + 1) % 3)] = a;
          r[std::size_t((axis + 2) % 3)] = b;
          const std::size_t i = index_of_ring(r);
          log_odds_[i] = kNeverSeen;
          saturated_free_[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
          target_votes_[i] = other_votes_[i] = 0;
        }
      }
    }
    origin_[axis] = wanted[axis];
  }
}

void OccupancyMap::observe(std::size_t i, const Eigen::Vector3i& v, std::int8_t delta, IntegrationStats& stats) {
  std::uint64_t& word = touched_[i >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (i & 63);
  if (word & bit) return;
  word |= bit;
  std::uint64_t& saturated = saturated_free_[i >> 6];
  if (delta < 0 && (saturated & bit)) {
    ++stats.misses;
    return;
  }
  std::int8_t& lo = log_odds_[i];
  const bool was_occupied = lo != kNeverSeen && lo > threshold_;
  const int base = lo == kNeverSeen ? 0 : lo;
  lo = static_cast<std::int8_t>(std::clamp<int>(base + delta, min_, max_));
  const bool now_occupied = lo > threshold_;
  if (lo == min_) {
    saturated |= bit;
  } else {
    saturated &= ~bit;
  }
  if (delta > 0) {
    ++stats.hits;
  } else {
    ++stats.misses;
  }
  if (now_occupied != was_occupied) {  // unknown -> free is no change for the distance field
    if (now_occupied) {
      ++stats.became_occupied;
    } else {
      ++stats.became_free;
    }
    if (changed_.size() < changed_.capacity()) changed_.push_back(v);
  }
}

IntegrationStats OccupancyMap::integrate(std::span<const LabeledPoint> points, const Eigen::Vector3f& origin) {
  IntegrationStats stats;
  changed_.clear();
  std::fill(touched_.begin(), touched_.end(), 0);  // 1.6 MB for the default window
  const float res = float(config_.resolution);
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
    const Eigen::Vector3i v = to_voxel(pt.position);
    if (!in_window(v)) continue;
    const std::size_t i = index(v);
    if (pt.label == PointLabel::kTarget && target_votes_[i] < 255) ++target_votes_[i];
    if (pt.label == PointLabel::kNonTarget && other_votes_[i] < 255) ++other_votes_[i];
    observe(i, v, hit_delta_, stats);
  }
  // Pass 2: free space along every ray (3D DDA, Amanatides and Woo), up to the voxel before
  // the endpoint, at most max_clear_range. The walk keeps the voxel's offset in the window and
  // its ring index up to date step by step, so the inner loop has no division or modulo.
  const auto& size = config_.size_voxels;
  for (const LabeledPoint& pt : points) {
    if (!pt.position.allFinite()) continue;
    Eigen::Vector3f d = pt.position - origin;
    const float range = d.norm();
    if (range < config_.min_ray_length) continue;
    d /= range;
    const float length = std::min(range, config_.max_clear_range);
    Eigen::Vector3i v = to_voxel(origin);
    const Eigen::Vector3i last = to_voxel(origin + d * length);
    const bool endpoint_is_hit = range <= config_.max_clear_range;
    std::array<int, 3> step{}, rel{}, ring{};
    std::array<float, 3> t_max{}, t_delta{};
    for (int a = 0; a < 3; ++a) {
      step[a] = d[a] > 0 ? 1 : (d[a] < 0 ? -1 : 0);
      const float boundary = (float(v[a]) + (step[a] > 0 ? 1.0F : 0.0F)) * res;
      t_max[a] = step[a] != 0 ? (boundary - origin[a]) / d[a] : INFINITY;
      t_delta[a] = step[a] != 0 ? res / std::abs(d[a]) : INFINITY;
      rel[a] = v[a] - origin_[a];
      ring[a] = floor_mod(v[a], size[a]);
    }
    while (true) {
      if (endpoint_is_hit && v == last) break;
      if (unsigned(rel[0]) < unsigned(size.x()) && unsigned(rel[1]) < unsigned(size.y()) &&
          unsigned(rel[2]) < unsigned(size.z())) {
        observe(index_of_ring(ring), v, miss_delta_, stats);
      }
      if (v == last) break;
      int a = 0;
      if (t_max[1] < t_max[a]) a = 1;
      if (t_max[2] < t_max[a]) a = 2;
      if (t_max[a] > length) break;  // float slack: the end voxel was stepped past
      v[a] += step[a];
      rel[a] += step[a];
      t_max[a] += t_delta[a];
      ring[a] += step[a];
      if (ring[a] == size[a]) {
        ring[a] = 0;
      } else if (ring[a] < 0) {
        ring[a] = size[a] - 1;
      }
    }
  }
  return stats;
}

VoxelState OccupancyMap::state(const Eigen::Vector3f& p) const {
  const Eigen::Vector3i v = to_voxel(p);
  if (!in_window(v)) return VoxelState::kUnknown;
  const std::int8_t lo = log_odds_[index(v)];
  if (lo == kNeverSeen) return VoxelState::kUnknown;
  return lo > threshold_ ? VoxelState::kOccupied : VoxelState::kFree;
}

bool OccupancyMap::occupied(const Eigen::Vector3i& v) const {
  if (!in_window(v)) return false;
  const std::int8_t lo = log_odds_[index(v)];
  return lo != kNeverSeen && lo > threshold_;
}

float OccupancyMap::target_share(const Eigen::Vector3f& p) const {
  const Eigen::Vector3i v = to_voxel(p);
  if (!in_window(v)) return -1.0F;
  const std::size_t i = index(v);
  const int total = target_votes_[i] + other_votes_[i];
  return total == 0 ? -1.0F : float(target_votes_[i]) / float(total);
}

}  // namespace flyco::mapping
