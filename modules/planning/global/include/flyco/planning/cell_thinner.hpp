// SPDX-License-Identifier: Apache-2.0
#pragma once
// One point per cubic cell: the first of a set's points in each cell of a grid, for a query that
// needs to know only whether points lie near a place (the scan loop's support mask), not how
// many. On the fire station's mapped target voxels (0.1 m), 0.25 m cells keep about one in six,
// and a "within 1 m" answer moves by at most the cell's diagonal (0.43 m) and in practice changed
// for 28 of 10,617 targets (issue 8, session 38).
//
// Hand-written rather than PCL's VoxelGrid: that one averages each cell (a point that is not
// one of the map's), sorts, and its headers are heavy; this is a linear pass over a hash table
// that is kept between calls, so a call allocates only when the set grows past all before it.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace flyco::planning {

class CellThinner {
 public:
  explicit CellThinner(float cell) : cell_(cell) {}

  // Writes over `out` the first point of `points` in each cell of `cell` m, in their order;
  // every point for a cell of 0 or less. Points that are not finite are dropped.
  void thin(std::span<const Eigen::Vector3f> points, std::vector<Eigen::Vector3f>& out);
  float cell() const { return cell_; }

 private:
  float cell_;
  std::vector<std::uint64_t> slots_;  // open addressing, linear probing: a cell's key + 1, 0 empty
};

}  // namespace flyco::planning
