// SPDX-License-Identifier: Apache-2.0
#include "flyco/topics/clearance_grid.hpp"

#include <cmath>

namespace flyco::topics {

ClearanceGrid::ClearanceGrid(ClearanceGridConfig config)
    : resolution_(config.resolution), size_(config.size_cells), cells_(std::size_t(size_.prod()), 0) {}

void ClearanceGrid::place(const Eigen::Vector3f& centre) {
  // Snapped to the cell grid, so the same world point keeps its cell as the box moves.
  const Eigen::Vector3f half = 0.5F * resolution_ * size_.cast<float>();
  origin_ = ((centre - half) / resolution_).array().floor().matrix() * resolution_;
}

float ClearanceGrid::clearance(const Eigen::Vector3f& p) const {
  Eigen::Vector3f unused;
  return clearance_and_gradient(p, unused);
}

float ClearanceGrid::clearance_and_gradient(const Eigen::Vector3f& p, Eigen::Vector3f& gradient) const {
  gradient.setZero();
  // Coordinates in cells, relative to the centre of cell 0.
  const Eigen::Vector3f u = (p - origin_) / resolution_ - Eigen::Vector3f::Constant(0.5F);
  if (!u.allFinite()) return 0.0F;
  const Eigen::Vector3f lo = u.array().floor();
  const int x = int(lo.x()), y = int(lo.y()), z = int(lo.z());
  if (x < 0 || y < 0 || z < 0 || x + 1 >= size_.x() || y + 1 >= size_.y() || z + 1 >= size_.z()) return 0.0F;
  const Eigen::Vector3f f = u - lo;
  float c[2][2][2];
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) c[k][j][i] = cell_clearance(x + i, y + j, z + k);
  // Along x, then y, then z; each derivative from the same corners.
  float cx[2][2], dx[2][2];
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) {
      cx[k][j] = c[k][j][0] + f.x() * (c[k][j][1] - c[k][j][0]);
      dx[k][j] = c[k][j][1] - c[k][j][0];
    }
  float cy[2], dxy[2], dy[2];
  for (int k = 0; k < 2; ++k) {
    cy[k] = cx[k][0] + f.y() * (cx[k][1] - cx[k][0]);
    dxy[k] = dx[k][0] + f.y() * (dx[k][1] - dx[k][0]);
    dy[k] = cx[k][1] - cx[k][0];
  }
  const float value = cy[0] + f.z() * (cy[1] - cy[0]);
  gradient = Eigen::Vector3f(dxy[0] + f.z() * (dxy[1] - dxy[0]), dy[0] + f.z() * (dy[1] - dy[0]), cy[1] - cy[0]) / resolution_;
  return value;
}

bool ClearanceGrid::known(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f u = (p - origin_) / resolution_;
  if (!u.allFinite()) return false;
  const int x = int(std::floor(u.x())), y = int(std::floor(u.y())), z = int(std::floor(u.z()));
  if (x < 0 || y < 0 || z < 0 || x >= size_.x() || y >= size_.y() || z >= size_.z()) return false;
  return (cells_[index(x, y, z)] & kKnownBit) != 0;
}

}  // namespace flyco::topics
