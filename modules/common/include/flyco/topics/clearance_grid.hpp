// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mapping stage's view of free space for the local planner: a coarse box around the drone
// with, per cell, the distance to the nearest occupied voxel and whether the cell was ever
// observed. The mapping thread fills one after each scan from its distance field and hands it
// over through a platform::TripleBuffer, so the 20 Hz planner reads a consistent map while
// the next scan is integrated, and neither thread locks or copies a megabyte.
//
// 0.2 m cells over 22.4 x 22.4 x 9.6 m: the 10 m horizon in every direction plus the A* box's
// margin, at the A* grid's own step. Distances are read back by trilinear interpolation, which
// is what the optimiser needs (a continuous gradient); a distance field is 1-Lipschitz, so
// interpolation between cell centres is off by at most the cell half-diagonal (0.17 m) next to
// an obstacle and far less in practice (measured in the unit test). Outside the box nothing is
// known and nothing is free.
#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace flyco::topics {

struct ClearanceGridConfig {
  float resolution = 0.2F;                        // m
  Eigen::Vector3i size_cells{112, 112, 48};       // 22.4 x 22.4 x 9.6 m
};

class ClearanceGrid {
 public:
  explicit ClearanceGrid(ClearanceGridConfig config = {});

  // The writer (mapping thread): place the box centred on `centre`, then set every cell.
  void place(const Eigen::Vector3f& centre);
  Eigen::Vector3f cell_centre(int x, int y, int z) const {
    return origin_ + resolution_ * Eigen::Vector3f(float(x) + 0.5F, float(y) + 0.5F, float(z) + 0.5F);
  }
  void set(int x, int y, int z, float clearance, bool known) {
    const auto mm = std::uint16_t(std::min(clearance, 30.0F) * 1000.0F + 0.5F);
    cells_[index(x, y, z)] = std::uint16_t(mm | (known ? kKnownBit : 0));
  }
  // The writer, after set(): lowers a cell's clearance to `clearance` if that is less, keeping
  // its known bit (an obstacle the map has not seen, e.g. a predicted surface).
  void lower(int x, int y, int z, float clearance) {
    std::uint16_t& c = cells_[index(x, y, z)];
    const auto mm = std::uint16_t(std::max(0.0F, std::min(clearance, 30.0F)) * 1000.0F + 0.5F);
    if (mm < (c & ~kKnownBit)) c = std::uint16_t(mm | (c & kKnownBit));
  }
  // The cell holding p; false outside the box.
  bool cell_of(const Eigen::Vector3f& p, Eigen::Vector3i& cell) const {
    const Eigen::Vector3f f = (p - origin_) / resolution_;
    if (!(f.minCoeff() >= 0.0F)) return false;
    cell = f.cast<int>();
    return cell.x() < size_.x() && cell.y() < size_.y() && cell.z() < size_.z();
  }
  bool cell_known(int x, int y, int z) const { return (cells_[index(x, y, z)] & kKnownBit) != 0; }
  // m, the value stored for one cell (no interpolation).
  float cell_clearance(int x, int y, int z) const { return float(cells_[index(x, y, z)] & ~kKnownBit) * 1e-3F; }
  std::int64_t t_sample_ns = 0;  // stack clock time of the newest scan in it
  std::uint64_t scan = 0;        // the mapping stage's scan counter

  // The reader (local planner).
  // m to the nearest obstacle, trilinear between cell centres; 0 outside the box.
  float clearance(const Eigen::Vector3f& p) const;
  // The same with its gradient (the interpolant's exact derivative).
  float clearance_and_gradient(const Eigen::Vector3f& p, Eigen::Vector3f& gradient) const;
  // Whether the cell holding p was ever observed; false outside the box.
  bool known(const Eigen::Vector3f& p) const;

  const Eigen::Vector3i& size() const { return size_; }
  float resolution() const { return resolution_; }
  const Eigen::Vector3f& origin() const { return origin_; }  // m, world: the box's low corner

 private:
  static constexpr std::uint16_t kKnownBit = 0x8000;
  std::size_t index(int x, int y, int z) const {
    return std::size_t(x) + std::size_t(size_.x()) * (std::size_t(y) + std::size_t(size_.y()) * std::size_t(z));
  }

  float resolution_;
  Eigen::Vector3i size_;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  std::vector<std::uint16_t> cells_;  // mm | known bit
};

}  // namespace flyco::topics
