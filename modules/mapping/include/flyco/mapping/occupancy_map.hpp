// SPDX-License-Identifier: Apache-2.0
#pragma once
// The real-time local map (paper, section "SLAM"; FIESTA-style at 0.1 m and 10 Hz): a rolling
// voxel grid around the drone with log-odds occupancy updated by casting each LiDAR point's ray
// from the sensor, and per-voxel target / non-target evidence from perception's labels.
//
// The grid is a ring buffer over global voxel coordinates: moving the window (recenter) only
// clears the slabs that scroll out, nothing is copied. Voxels are stored in 8 x 8 x 8 bricks
// so a ray's walk stays within few cache lines and pages whichever way it goes; integration is
// bound by memory access, not arithmetic, so occupancy takes one byte per voxel and "already
// updated in this scan" one bit. All storage is allocated at construction; integrate() does not
// allocate.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace flyco::mapping {

enum class PointLabel : std::uint8_t { kUnlabeled = 0, kNonTarget = 1, kTarget = 2 };

struct LabeledPoint {
  Eigen::Vector3f position;  // m, world ENU (already deskewed)
  PointLabel label = PointLabel::kUnlabeled;
};

struct OccupancyMapConfig {
  double resolution = 0.1;                        // m
  Eigen::Vector3i size_voxels{320, 320, 128};     // 32 x 32 x 12.8 m at 0.1 m; multiples of 8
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

enum class VoxelState : std::uint8_t { kUnknown, kFree, kOccupied };

struct IntegrationStats {
  std::uint32_t points = 0;
  std::uint32_t rejected = 0;      // non-finite coordinates
  std::uint32_t hits = 0;          // voxels updated as occupied
  std::uint32_t misses = 0;        // voxels updated as free
  std::uint32_t became_occupied = 0;
  std::uint32_t became_free = 0;
};

class OccupancyMap {
 public:
  explicit OccupancyMap(OccupancyMapConfig config);

  // Moves the window so that `center` is in its middle; voxels leaving it are forgotten.
  void recenter(const Eigen::Vector3f& center);

  // One scan: every point's ray from `sensor_origin` (m, world). Non-finite points are counted
  // and skipped. A voxel is updated at most once per scan, and a hit wins over a pass-through.
  IntegrationStats integrate(std::span<const LabeledPoint> points, const Eigen::Vector3f& sensor_origin);

  VoxelState state(const Eigen::Vector3f& p) const;
  // By global voxel coordinates; false outside the window.
  bool occupied(const Eigen::Vector3i& voxel) const;
  Eigen::Vector3i voxel_of(const Eigen::Vector3f& p) const { return to_voxel(p); }
  bool contains(const Eigen::Vector3i& voxel) const { return in_window(voxel); }
  // Ring-buffer slot of a voxel in the window; maps sharing this window's size can use it.
  std::size_t slot(const Eigen::Vector3i& voxel) const { return index(voxel); }
  // The same on plain coordinates, for inner loops (cheap even in unoptimised builds).
  bool contains(int x, int y, int z) const {
    const unsigned dx = unsigned(x - origin_.x()), dy = unsigned(y - origin_.y()), dz = unsigned(z - origin_.z());
    return dx < unsigned(config_.size_voxels.x()) && dy < unsigned(config_.size_voxels.y()) &&
           dz < unsigned(config_.size_voxels.z());
  }
  std::size_t slot(int x, int y, int z) const {
    return index_of_ring({wrap(x, config_.size_voxels.x()), wrap(y, config_.size_voxels.y()),
                          wrap(z, config_.size_voxels.z())});
  }
  bool occupied(int x, int y, int z) const {
    if (!contains(x, y, z)) return false;
    const std::int8_t lo = log_odds_[slot(x, y, z)];
    return lo != -128 && lo > threshold_;
  }
  std::size_t slot_count() const { return log_odds_.size(); }
  // Target evidence share of an occupied voxel (0 = only non-target labels, 1 = only target);
  // negative when it never had a label.
  float target_share(const Eigen::Vector3f& p) const;
  bool in_window(const Eigen::Vector3f& p) const;

  // Voxels whose occupied/free state flipped during the last integrate() (global voxel
  // coordinates), for the incremental distance field.
  const std::vector<Eigen::Vector3i>& changed_voxels() const { return changed_; }

  double resolution() const { return config_.resolution; }
  Eigen::Vector3i window_origin() const { return origin_; }  // global voxel of the window's corner
  const OccupancyMapConfig& config() const { return config_; }

 private:
  static int wrap(int a, int n) {
    const int r = a % n;
    return r < 0 ? r + n : r;
  }
  static constexpr int kBrickBits = 3;  // 8 voxels a side
  static constexpr int kBrickMask = (1 << kBrickBits) - 1;

  Eigen::Vector3i to_voxel(const Eigen::Vector3f& p) const;
  bool in_window(const Eigen::Vector3i& v) const;
  std::size_t index_of_ring(const std::array<int, 3>& ring) const {
    const std::size_t brick =
        (std::size_t(ring[2] >> kBrickBits) * bricks_[1] + std::size_t(ring[1] >> kBrickBits)) * bricks_[0] +
        std::size_t(ring[0] >> kBrickBits);
    return (brick << (3 * kBrickBits)) |
           std::size_t(((ring[2] & kBrickMask) << (2 * kBrickBits)) | ((ring[1] & kBrickMask) << kBrickBits) |
                       (ring[0] & kBrickMask));
  }
  std::size_t index(const Eigen::Vector3i& v) const;
  // Applies one observation to voxel `i` unless it was updated in this scan already.
  void observe(std::size_t i, const Eigen::Vector3i& v, std::int8_t delta, IntegrationStats& stats);
  static std::int8_t quantise(float log_odds);

  OccupancyMapConfig config_;
  std::array<std::size_t, 3> bricks_{};      // bricks along each axis
  Eigen::Vector3i origin_{0, 0, 0};
  // Log-odds in twentieths (int8: -6.35 .. 6.35); -128 marks a voxel never observed.
  std::vector<std::int8_t> log_odds_;
  std::vector<std::uint64_t> touched_;  // one bit per voxel: updated in the current scan
  // One bit per voxel: at the free clamp, so another miss would change nothing. Most rays pass
  // through space seen free many times; this bit spares the occupancy byte's cache miss.
  std::vector<std::uint64_t> saturated_free_;
  std::vector<std::uint8_t> target_votes_, other_votes_;
  std::vector<Eigen::Vector3i> changed_;
  std::int8_t hit_delta_, miss_delta_, min_, max_, threshold_;
};

}  // namespace flyco::mapping
