// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/clearance_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace flyco::mapping {
namespace {

// The grid's cells along one axis, split into runs whose voxels lie in the same map brick.
// The default grid's 112 cells of two voxels cross 29 bricks at most. Past kMaxRuns the rest
// stays in the last run: the sweep is slower there, the values the same.
struct BrickRuns {
  static constexpr int kMaxRuns = 256;
  std::array<int, kMaxRuns + 1> begin{};  // cell index where run r begins; begin[count] = cells
  int count = 0;
};

// Cells 0..cells-1 read voxels first + stride * c; a run ends where the voxel's brick changes.
void split_into_bricks(int first, int stride, int cells, BrickRuns& runs) {
  const auto brick_of = [&](int c) {
    const int v = first + stride * c;
    return v >= 0 ? v / OccupancyMap::kBrickSide : -((-v + OccupancyMap::kBrickSide - 1) / OccupancyMap::kBrickSide);
  };
  runs.count = 0;
  for (int c = 0; c < cells; ++c)
    if ((c == 0 || brick_of(c) != brick_of(c - 1)) && runs.count < BrickRuns::kMaxRuns) runs.begin[std::size_t(runs.count++)] = c;
  runs.begin[std::size_t(runs.count)] = cells;
}

// Asks for the rows of brick run (rx, ry, rz) that the sweep reads next: while it works on
// one brick the next one's cache lines arrive.
void prefetch_brick(const OccupancyMap& map, const DistanceField& field, const Eigen::Vector3i& first, int stride,
                    const std::array<BrickRuns, 3>& runs, int rx, int ry, int rz) {
  Eigen::Vector3i v;
  v.x() = first.x() + stride * runs[0].begin[std::size_t(rx)];
  for (int z = runs[2].begin[std::size_t(rz)]; z < runs[2].begin[std::size_t(rz) + 1]; ++z) {
    v.z() = first.z() + stride * z;
    for (int y = runs[1].begin[std::size_t(ry)]; y < runs[1].begin[std::size_t(ry) + 1]; ++y) {
      v.y() = first.y() + stride * y;
      field.prefetch(v);
      map.prefetch(v);
    }
  }
}

}  // namespace

void export_clearance(const OccupancyMap& map, const DistanceField& field, const Eigen::Vector3f& centre,
                      topics::ClearanceGrid& grid) {
  grid.place(centre);
  const Eigen::Vector3i& n = grid.size();
  // Cells are whole multiples of the map's voxels (0.2 m over 0.1 m), so a cell's centre is a
  // voxel corner: each cell reads the voxel on the low side of that corner (a quarter voxel
  // below it, clear of float rounding), stepping through voxels in integers.
  const int stride = std::max(1, int(std::lround(grid.resolution() / map.resolution())));
  const Eigen::Vector3i first =
      map.voxel_of(grid.cell_centre(0, 0, 0) - Eigen::Vector3f::Constant(0.25F * float(map.resolution())));
  // Brick by brick rather than row by row: a row crosses a brick every few cells and each read
  // of the field or the map missed the cache (the export took 33 ms a scan, 10 a second, on the
  // mapping thread). Within a brick the reads fall on a few kilobytes in order. The values are
  // the same whatever the order.
  std::array<BrickRuns, 3> runs;
  for (int a = 0; a < 3; ++a) split_into_bricks(first[a], stride, n[a], runs[std::size_t(a)]);
  Eigen::Vector3i v;
  for (int rz = 0; rz < runs[2].count; ++rz)
    for (int ry = 0; ry < runs[1].count; ++ry)
      for (int rx = 0; rx < runs[0].count; ++rx) {
        if (rx + 1 < runs[0].count) prefetch_brick(map, field, first, stride, runs, rx + 1, ry, rz);
        for (int z = runs[2].begin[std::size_t(rz)]; z < runs[2].begin[std::size_t(rz) + 1]; ++z) {
          v.z() = first.z() + stride * z;
          for (int y = runs[1].begin[std::size_t(ry)]; y < runs[1].begin[std::size_t(ry) + 1]; ++y) {
            v.y() = first.y() + stride * y;
            for (int x = runs[0].begin[std::size_t(rx)]; x < runs[0].begin[std::size_t(rx) + 1]; ++x) {
              v.x() = first.x() + stride * x;
              // Outside the map's window the field knows nothing: no obstacle seen, nothing observed.
              grid.set(x, y, z, field.voxel_distance(v), map.voxel_state(v) != VoxelState::kUnknown);
            }
          }
        }
      }
}

}  // namespace flyco::mapping
