// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/target_map.hpp"

#include <cstdint>

#include "flyco/mapping/voxel_key.hpp"

namespace flyco::mapping {

TargetMap::TargetMap(TargetMapConfig config) : config_(config), votes_(config.capacity) {}

TargetAddStats TargetMap::add(std::span<const LabeledPoint> points) {
  TargetAddStats stats;
  for (const LabeledPoint& pt : points) {
    if (pt.label == PointLabel::kUnlabeled) continue;
    std::uint64_t key = 0;
    if (!VoxelKey::pack(pt.position, config_.resolution, key)) {
      ++stats.rejected;
      continue;
    }
    if (pt.label == PointLabel::kTarget) {
      ++stats.target_points;
      bool inserted = false;
      Votes* v = votes_.insert(key, inserted);
      if (v == nullptr) {
        ++stats.dropped_full;
        continue;
      }
      if (inserted) ++stats.new_voxels;
      if (v->target < UINT16_MAX) ++v->target;
    } else if (Votes* v = votes_.find(key); v != nullptr && v->other < UINT16_MAX) {
      ++v->other;
    }
  }
  return stats;
}

void TargetMap::export_voxels(std::vector<TargetVoxel>& out) const {
  out.clear();
  votes_.for_each([&](std::uint64_t key, const Votes& v) {
    const float share = float(v.target) / float(v.target + v.other);
    if (share >= config_.min_target_share) out.push_back({VoxelKey::centre(key, config_.resolution), share});
  });
}

float TargetMap::share(const Eigen::Vector3f& p) const {
  std::uint64_t key = 0;
  if (!VoxelKey::pack(p, config_.resolution, key)) return -1.0F;
  const Votes* v = votes_.find(key);
  return v == nullptr ? -1.0F : float(v->target) / float(v->target + v->other);
}

}  // namespace flyco::mapping
