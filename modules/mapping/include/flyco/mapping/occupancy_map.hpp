// SPDX-License-Identifier: Apache-2.0
#pragma once
// The real-time local map (paper, section "SLAM"; FIESTA-style at 0.1 m and 10 Hz): a rolling
// voxel grid around the drone with log-odds occupancy updated by casting each LiDAR point's ray
// from the sensor, and per-voxel target / non-target evidence from perception's labels.
//
// The grid is a ring buffer over global voxel coordinates: moving the window (recenter) only
// clears the slabs that scroll out, nothing is copied. Window sizes are powers of two so the
// ring wrap is a mask. Voxels are stored in 8 x 8 x 8 bricks so a ray's walk stays within few
// cache lines whichever way it goes, and a brick's per-scan bits are one cache line; integration
// is bound by memory access, not arithmetic, so occupancy takes one byte per voxel and "already
// updated in this scan" one bit. All storage is allocated at construction; integrate() does not
// allocate.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::mapping {

enum class PointLabel : std::uint8_t { kUnlabeled = 0, kNonTarget = 1, kTarget = 2 };

struct LabeledPoint {
  Eigen::Vector3f position;  // m, world ENU (already deskewed)
  PointLabel label = PointLabel::kUnlabeled;
};

struct OccupancyMapConfig {
  double resolution = 0.1;                        // m
  // 25.6 x 25.6 x 12.8 m at 0.1 m: the local planner's 10 m horizon and the drone's radius fit
  // with margin. Powers of two, at least 8.
  Eigen::Vector3i size_voxels{256, 256, 128};
  float log_odds_hit = 0.85F;                     // ~ p = 0.7
  float log_odds_miss = -0.4F;                    // ~ p = 0.4
  float log_odds_min = -2.0F;
  float log_odds_max = 3.5F;
  float occupied_threshold = 0.0F;                // log-odds above: occupied
  float max_hit_range = 40.0F;    // m; returns up to this range mark their voxel occupied
  // m; free space is carved along each ray only this far from the sensor. Carving costs one
  // memory access per voxel passed, and with ~20,000 diverging rays per scan almost every voxel
  // passed is a different one, so this is the knob that buys the 10 Hz budget.
  float max_clear_range = 8.0F;
  float min_ray_length = 0.1F;    // m; the Mid-360's blind zone
};

// Why a configuration cannot be used (sizes not powers of two, resolution or ranges not
// positive, thresholds outside the clamps), naming the field.
platform::Status validate(const OccupancyMapConfig& config);

enum class VoxelState : std::uint8_t { kUnknown, kFree, kOccupied };

struct IntegrationStats {
  std::uint32_t points = 0;
  std::uint32_t rejected = 0;      // non-finite coordinates
  std::uint32_t outside = 0;       // endpoint outside the window (its ray is still carved)
  std::uint32_t hits = 0;          // voxels updated as occupied
  std::uint32_t misses = 0;        // voxels updated as free
  std::uint32_t walked = 0;        // voxels the rays passed (with repeats), the carving's work
  std::uint32_t became_occupied = 0;
  std::uint32_t became_free = 0;
  bool changes_truncated = false;  // more flips than changed_voxels() holds
};

// One observed voxel, as visited by OccupancyMap::drain_dirty().
struct VoxelSnapshot {
  Eigen::Vector3i voxel;       // global voxel coordinates
  float log_odds = 0;
  std::uint8_t target_votes = 0, other_votes = 0;
};

class OccupancyMap {
 public:
  // `config` must pass validate().
  explicit OccupancyMap(OccupancyMapConfig config);

  // Moves the window so that `center` is in its middle; voxels leaving it are forgotten (drain
  // them first to keep them). Returns whether the window moved.
  bool recenter(const Eigen::Vector3f& center);

  // One scan: every point's ray from `sensor_origin` (m, world). Non-finite points are counted
  // and skipped. A voxel is updated at most once per scan, and a hit wins over a pass-through.
  IntegrationStats integrate(std::span<const LabeledPoint> points, const Eigen::Vector3f& sensor_origin);

  VoxelState state(const Eigen::Vector3f& p) const { return voxel_state(voxel_of(p)); }
  VoxelState voxel_state(const Eigen::Vector3i& v) const;  // global voxel coordinates
  bool occupied(const Eigen::Vector3i& v) const { return occupied(v.x(), v.y(), v.z()); }
  Eigen::Vector3i voxel_of(const Eigen::Vector3f& p) const;
  Eigen::Vector3f centre_of(const Eigen::Vector3i& v) const {
    return (v.cast<float>() + Eigen::Vector3f::Constant(0.5F)) * float(config_.resolution);
  }
  bool contains(const Eigen::Vector3i& v) const { return contains(v.x(), v.y(), v.z()); }
  bool contains(int x, int y, int z) const {
    return axis_[0].contains(x) && axis_[1].contains(y) && axis_[2].contains(z);
  }
  // Ring-buffer slot of a voxel in the window; maps sharing this window's size can use it.
  std::size_t slot(const Eigen::Vector3i& v) const { return slot(v.x(), v.y(), v.z()); }
  std::size_t slot(int x, int y, int z) const { return axis_[0].part(x) | axis_[1].part(y) | axis_[2].part(z); }
  bool occupied(int x, int y, int z) const {
    if (!contains(x, y, z)) return false;
    const std::int8_t lo = log_odds_[slot(x, y, z)];
    return lo != kNeverSeen && lo > threshold_;
  }
  std::size_t slot_count() const { return log_odds_.size(); }
  // Asks the cache for voxel v's occupancy ahead of reading it (a sweep's next brick).
  void prefetch(const Eigen::Vector3i& v) const {
    if (contains(v)) __builtin_prefetch(&log_odds_[slot(v)]);
  }
  // Target evidence share of an occupied voxel (0 = only non-target labels, 1 = only target);
  // negative when it never had a label.
  float target_share(const Eigen::Vector3f& p) const;
  bool in_window(const Eigen::Vector3f& p) const { return contains(voxel_of(p)); }

  // Voxels whose occupied/free state flipped during the last integrate() (global voxel
  // coordinates), for the incremental distance field.
  const std::vector<Eigen::Vector3i>& changed_voxels() const { return changed_; }

  // Calls visit(slot) for the ring slot of every voxel that leaves the window when its corner
  // moves from `from` to `to`: the slots the new space takes over. A ring slot holds every
  // global voxel congruent to it, so these are the slots to clear (the map's and any map
  // sharing its layout, such as the distance field's).
  template <class Visit>
  void for_each_leaving_slot(const Eigen::Vector3i& from, const Eigen::Vector3i& to, Visit&& visit) const;

  // Visits every observed voxel of the bricks updated since the last drain and marks them clean:
  // how the mission-long OctoMap copy follows the window (OctomapExport).
  template <class Visit>
  void drain_dirty(Visit&& visit);

  double resolution() const { return config_.resolution; }
  Eigen::Vector3i window_origin() const { return origin_; }  // global voxel of the window's corner
  const OccupancyMapConfig& config() const { return config_; }

  // Voxels are stored in cubic bricks of this many a side (global voxel coordinates c with the
  // same floor(c / kBrickSide) along every axis share one brick): a sweep that visits a brick's
  // voxels before the next brick's reads memory in order.
  static constexpr int kBrickSide = 8;

 private:
  static constexpr int kBrickBits = 3;  // 8 voxels a side
  static_assert(kBrickSide == 1 << kBrickBits);
  static constexpr unsigned kBrickMask = (1U << kBrickBits) - 1;
  static constexpr std::int8_t kNeverSeen = -128;
  static constexpr float kScale = 20.0F;  // log-odds are stored in twentieths

  void observe_hit(std::size_t i, const Eigen::Vector3i& v, IntegrationStats& stats);
  // Returns whether the voxel turned from occupied to free.
  bool observe_miss(std::size_t i, IntegrationStats& stats);
  void record_flip(bool now_occupied, const Eigen::Vector3i& v, IntegrationStats& stats);
  void carve(const Eigen::Vector3f& origin, const Eigen::Vector3f& end, bool stop_before_end, IntegrationStats& stats);
  // Global coordinate along `axis` of a window voxel whose ring coordinate is `ring`.
  int global_of_ring(int axis, unsigned ring) const {
    return origin_[axis] + int((ring - unsigned(origin_[axis])) & axis_[std::size_t(axis)].mask);
  }
  static std::int8_t quantise(float log_odds);

  OccupancyMapConfig config_;
  std::array<int, 2> brick_shift_{};       // log2 of bricks along x, and along x times y
  // One axis's share of a slot and of the window test: slot(x, y, z) is the bitwise or of
  // part(x), part(y), part(z) of the three axes.
  struct AxisLayout {
    unsigned mask = 0;
    int outer_shift = 0;  // where this axis's brick coordinate goes in the slot
    int inner_shift = 0;  // where its coordinate inside the brick goes
    int origin = 0;       // window origin along the axis
    unsigned size = 0;
    std::size_t part(int c) const {
      const unsigned r = unsigned(c) & mask;
      return (std::size_t(r >> kBrickBits) << outer_shift) | (std::size_t(r & kBrickMask) << inner_shift);
    }
    bool contains(int c) const { return unsigned(c - origin) < size; }
  };
  std::array<AxisLayout, 3> axis_{};
  Eigen::Vector3i origin_{0, 0, 0};
  // Log-odds in twentieths (int8: -6.35 .. 6.35); kNeverSeen marks a voxel never observed.
  std::vector<std::int8_t> log_odds_;
  // Two bits per voxel, for 64 voxels side by side so a ray's step reads one cache line:
  // touched: updated in the current scan; saturated_free: at the free clamp, so another miss
  // would change nothing. Most rays pass through space seen free many times; the second bit
  // spares the occupancy byte's cache miss.
  struct VoxelBits {
    std::uint64_t touched = 0, saturated_free = 0;
  };
  std::vector<VoxelBits> bits_;
  std::vector<std::uint64_t> dirty_bricks_;  // one bit per brick: updated since the last drain
  std::vector<std::uint8_t> target_votes_, other_votes_;
  std::vector<Eigen::Vector3i> changed_;
  std::int8_t hit_delta_, miss_delta_, min_, max_, threshold_;
};

template <class Visit>
void OccupancyMap::for_each_leaving_slot(const Eigen::Vector3i& from, const Eigen::Vector3i& to, Visit&& visit) const {
  const Eigen::Vector3i& s = config_.size_voxels;
  Eigen::Vector3i corner = from;  // the window moves one axis at a time
  for (int axis = 0; axis < 3; ++axis) {
    const int shift = to[axis] - corner[axis];
    const int count = std::min(std::abs(shift), s[axis]);
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int k = 0; k < count; ++k) {
      Eigen::Vector3i v;
      // Moving up, the low end leaves; moving down, the high end.
      v[axis] = shift > 0 ? corner[axis] + k : corner[axis] + s[axis] - 1 - k;
      for (int a = 0; a < s[a1]; ++a) {
        v[a1] = a;
        for (int b = 0; b < s[a2]; ++b) {
          v[a2] = b;
          visit(slot(v));
        }
      }
    }
    corner[axis] = to[axis];
  }
}

template <class Visit>
void OccupancyMap::drain_dirty(Visit&& visit) {
  constexpr std::size_t kBrickVoxels = std::size_t{1} << (3 * kBrickBits);
  for (std::size_t w = 0; w < dirty_bricks_.size(); ++w) {
    for (std::uint64_t bits = dirty_bricks_[w]; bits != 0; bits &= bits - 1) {
      const std::size_t brick = w * 64 + std::size_t(__builtin_ctzll(bits));
      const unsigned bx = unsigned(brick) & ((1U << brick_shift_[0]) - 1);
      const unsigned by = unsigned(brick >> brick_shift_[0]) & ((1U << (brick_shift_[1] - brick_shift_[0])) - 1);
      const unsigned bz = unsigned(brick >> brick_shift_[1]);
      for (std::size_t k = 0; k < kBrickVoxels; ++k) {
        const std::size_t i = brick * kBrickVoxels + k;
        if (log_odds_[i] == kNeverSeen) continue;
        const unsigned rx = (bx << kBrickBits) | unsigned(k & kBrickMask);
        const unsigned ry = (by << kBrickBits) | unsigned((k >> kBrickBits) & kBrickMask);
        const unsigned rz = (bz << kBrickBits) | unsigned(k >> (2 * kBrickBits));
        visit(VoxelSnapshot{{global_of_ring(0, rx), global_of_ring(1, ry), global_of_ring(2, rz)},
                            float(log_odds_[i]) / kScale, target_votes_[i], other_votes_[i]});
      }
    }
    dirty_bricks_[w] = 0;
  }
}

}  // namespace flyco::mapping
