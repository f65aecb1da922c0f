// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/closure_memory.hpp"

#include <cmath>

#include "flyco/mapping/voxel_key.hpp"

namespace flyco::prediction {

using mapping::VoxelKey;

std::size_t ClosureMemory::apply(VoxelGrid& solid, const Normalisation& n) const {
  if (held_.empty()) return 0;
  std::size_t filled = 0;
  for (int k = 0; k < solid.nz; ++k) {
    for (int j = 0; j < solid.ny; ++j) {
      for (int i = 0; i < solid.nx; ++i) {
        std::uint8_t& s = solid.at(i, j, k);
        if (s != 0) continue;
        std::uint64_t key = 0;
        if (!VoxelKey::pack(n.to_world(solid.centre(i, j, k)).cast<float>(), cell_, key)) continue;
        if (held_.count(key) != 0) {
          s = 1;
          ++filled;
        }
      }
    }
  }
  return filled;
}

void ClosureMemory::remember(const VoxelGrid& solid, const std::vector<std::uint8_t>& filled, const Normalisation& n) {
  for (auto it = held_.begin(); it != held_.end();) it = --it->second <= 0 ? held_.erase(it) : std::next(it);
  if (hold_ <= 0) return;
  // A grid cell may be larger than the memory's: remember each memory cell it covers.
  const double side = double(solid.cell) * n.scale;
  const int sub = std::max(1, int(std::lround(side / cell_)));
  const float step = solid.cell / float(sub);
  for (int k = 0; k < solid.nz; ++k) {
    for (int j = 0; j < solid.ny; ++j) {
      for (int i = 0; i < solid.nx; ++i) {
        if (filled[solid.index(i, j, k)] == 0) continue;
        const Eigen::Vector3f corner = solid.origin + solid.cell * Eigen::Vector3f(float(i), float(j), float(k));
        for (int c = 0; c < sub * sub * sub; ++c) {
          const Eigen::Vector3f p = corner + step * Eigen::Vector3f(float(c % sub) + 0.5F, float((c / sub) % sub) + 0.5F, float(c / (sub * sub)) + 0.5F);
          std::uint64_t key = 0;
          if (VoxelKey::pack(n.to_world(p).cast<float>(), cell_, key)) held_[key] = hold_;
        }
      }
    }
  }
}

}  // namespace flyco::prediction
