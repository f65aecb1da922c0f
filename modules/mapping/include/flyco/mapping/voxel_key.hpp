// SPDX-License-Identifier: Apache-2.0
#pragma once
// Global voxel coordinates packed into one non-zero 64-bit key (21 bits per axis, +-2^20 voxels:
// +-104 km at 0.1 m), for the hash-map-backed sparse maps (TargetMap, perception's clusters).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace flyco::mapping {

struct VoxelKey {
  static constexpr int kBits = 21;
  static constexpr std::int64_t kBias = std::int64_t{1} << 20;

  // False when a coordinate is out of range (or would give the reserved key 0).
  static bool pack(const Eigen::Vector3i& v, std::uint64_t& key) {
    std::uint64_t packed = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t c = std::int64_t(v[a]) + kBias;
      if (c < 1 || c >= (std::int64_t{1} << kBits)) return false;
      packed |= std::uint64_t(c) << (kBits * a);
    }
    key = packed;
    return true;
  }
  // The voxel of a point at `resolution`; false when not finite or out of range.
  static bool pack(const Eigen::Vector3f& p, double resolution, std::uint64_t& key) {
    if (!p.allFinite()) return false;
    Eigen::Vector3i v;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor(double(p[a]) / resolution);
      if (!(std::abs(c) < double(kBias))) return false;
      v[a] = int(c);
    }
    return pack(v, key);
  }
  static Eigen::Vector3i unpack(std::uint64_t key) {
    Eigen::Vector3i v;
    for (int a = 0; a < 3; ++a)
      v[a] = int(std::int64_t((key >> (kBits * a)) & ((std::uint64_t{1} << kBits) - 1)) - kBias);
    return v;
  }
  static Eigen::Vector3f centre(std::uint64_t key, double resolution) {
    return ((unpack(key).cast<double>().array() + 0.5) * resolution).cast<float>().matrix();
  }
};

}  // namespace flyco::mapping
