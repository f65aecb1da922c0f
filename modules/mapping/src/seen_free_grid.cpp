// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/seen_free_grid.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::mapping {

namespace {
int floor_div(int a, int n) { return a >= 0 ? a / n : -((-a + n - 1) / n); }
int ceil_div(int a, int n) { return -floor_div(-a, n); }
}  // namespace

SeenFreeGrid::SeenFreeGrid(SeenFreeGridConfig config, double map_resolution)
    : config_(config),
      voxels_per_cell_(std::max(1, int(std::lround(config.cell / map_resolution)))),
      resolution_(map_resolution),
      cell_(float(voxels_per_cell_ * map_resolution)) {
  config_.size_cells = config_.size_cells.cwiseMax(1);
  free_.assign(std::size_t(config_.size_cells.prod()), 0);
}

void SeenFreeGrid::anchor(const Eigen::Vector3f& centre) {
  if (free_.empty()) return;
  const Eigen::Vector3i centre_voxel = (centre.cast<double>() / resolution_).array().floor().cast<int>();
  origin_voxel_ = centre_voxel - voxels_per_cell_ * (config_.size_cells / 2);
  std::fill(free_.begin(), free_.end(), std::uint8_t{0});
  anchored_ = true;
}

SeenFreeUpdate SeenFreeGrid::update(const OccupancyMap& map, const Eigen::AlignedBox3f& region) {
  SeenFreeUpdate stats;
  if (!anchored_ || region.isEmpty()) return stats;
  const int n = voxels_per_cell_;
  const Eigen::Vector3i window_lo = map.window_origin();
  const Eigen::Vector3i window_hi = window_lo + map.config().size_voxels;  // exclusive
  // Voxels of the region, clipped to the window, then the cells wholly inside those.
  const Eigen::Vector3i region_lo = (region.min().cast<double>() / resolution_).array().floor().cast<int>();
  const Eigen::Vector3i region_hi = (region.max().cast<double>() / resolution_).array().ceil().cast<int>();
  const Eigen::Vector3i lo = region_lo.cwiseMax(window_lo) - origin_voxel_;
  const Eigen::Vector3i hi = region_hi.cwiseMin(window_hi) - origin_voxel_;
  Eigen::Vector3i first, last;  // cells, last exclusive
  for (int a = 0; a < 3; ++a) {
    first[a] = std::max(0, ceil_div(lo[a], n));
    last[a] = std::min(config_.size_cells[a], floor_div(hi[a], n));
  }
  const Eigen::Vector3i& size = config_.size_cells;
  for (int k = first.z(); k < last.z(); ++k) {
    for (int j = first.y(); j < last.y(); ++j) {
      for (int i = first.x(); i < last.x(); ++i) {
        ++stats.cells_visited;
        const Eigen::Vector3i corner = origin_voxel_ + n * Eigen::Vector3i(i, j, k);
        bool all_free = true, any_occupied = false;
        for (int z = 0; z < n && !any_occupied; ++z) {
          for (int y = 0; y < n && !any_occupied; ++y) {
            for (int x = 0; x < n; ++x) {
              const VoxelState s = map.voxel_state(corner + Eigen::Vector3i(x, y, z));
              if (s == VoxelState::kFree) continue;
              all_free = false;
              if (s == VoxelState::kOccupied) {
                any_occupied = true;
                break;
              }
            }
          }
        }
        std::uint8_t& cell = free_[(std::size_t(k) * size.y() + j) * size.x() + i];
        if (all_free && cell == 0) {
          cell = 1;
          ++stats.became_free;
        } else if (any_occupied && cell != 0) {
          cell = 0;
          ++stats.became_not_free;
        }
      }
    }
  }
  return stats;
}

bool SeenFreeGrid::is_free(const Eigen::Vector3d& p) const {
  if (!anchored_ || !p.allFinite()) return false;
  const Eigen::Vector3d g = (p / resolution_ - origin_voxel_.cast<double>()) / double(voxels_per_cell_);
  const Eigen::Vector3i c = g.array().floor().cast<int>();
  const Eigen::Vector3i& size = config_.size_cells;
  if ((c.array() < 0).any() || (c.array() >= size.array()).any()) return false;
  return free_[(std::size_t(c.z()) * size.y() + c.y()) * size.x() + c.x()] != 0;
}

std::size_t SeenFreeGrid::free_cells() const { return std::size_t(std::count(free_.begin(), free_.end(), std::uint8_t{1})); }

}  // namespace flyco::mapping
