// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the LiDAR has seen empty space around the target, for the whole mission: a coarse grid
// (0.5 m cells) of cells whose every map voxel the rolling window held as free. The window
// forgets what scrolls out; this keeps it, so the prediction request can carry the space
// around the target the map has seen empty (PredictionRequest::free_space), and the predictor
// carves it (geometric_predictor.hpp, step 2): predicted surface there was never going to be
// seen, yet the planner would keep sending the drone to look at it.
//
// A cell turns free when all its voxels are free in one update, turns back when any is occupied,
// and otherwise (some unknown: not seen yet, or just scrolled into the window) keeps what it
// was. Cells beyond the grid read not free, so what it cannot hold is never carved.
// Storage is allocated at construction; update() and is_free() do not allocate.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "flyco/mapping/occupancy_map.hpp"

namespace flyco::mapping {

struct SeenFreeGridConfig {
  float cell = 0.5F;  // m; rounded to a whole number of map voxels
  // 96 x 96 x 48 m at 0.5 m, centred on the anchor (the target as first mapped).
  Eigen::Vector3i size_cells{192, 192, 96};
};

struct SeenFreeUpdate {
  std::uint32_t cells_visited = 0;  // wholly inside the window and the region
  std::uint32_t became_free = 0, became_not_free = 0;
};

class SeenFreeGrid {
 public:
  // No cells: never anchored, nothing free (what a snapshot holds before its first copy).
  SeenFreeGrid() = default;
  // `map_resolution`: the occupancy map's voxel size (m).
  SeenFreeGrid(SeenFreeGridConfig config, double map_resolution);

  // Centres the grid on `centre` (m, world) and forgets every cell (a grid without cells stays
  // unanchored).
  void anchor(const Eigen::Vector3f& centre);
  bool anchored() const { return anchored_; }

  // Looks at the cells that lie wholly inside both `region` (m, world) and the map's window.
  // Nothing before anchor().
  SeenFreeUpdate update(const OccupancyMap& map, const Eigen::AlignedBox3f& region);

  // Whether the cell holding `p` (m, world) has been seen free.
  bool is_free(const Eigen::Vector3d& p) const;
  float cell() const { return cell_; }
  std::size_t free_cells() const;

 private:
  SeenFreeGridConfig config_;
  int voxels_per_cell_ = 1;
  double resolution_ = 0.1;
  float cell_ = 0.5F;
  bool anchored_ = false;
  Eigen::Vector3i origin_voxel_ = Eigen::Vector3i::Zero();  // map voxel at cell (0, 0, 0)'s corner
  std::vector<std::uint8_t> free_;                          // x fastest; 1 = seen free
};

}  // namespace flyco::mapping
