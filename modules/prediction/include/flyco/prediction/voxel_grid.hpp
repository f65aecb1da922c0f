// SPDX-License-Identifier: Apache-2.0
#pragma once
// A dense box of cubic cells over the normalised target frame, the working space of the
// geometric predictor and its mesher. One byte per cell; the caller says what the byte means.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace flyco::prediction {

struct VoxelGrid {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // corner of cell (0, 0, 0)
  float cell = 1;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> value;

  void reset(const Eigen::Vector3f& corner, float cell_size, int x, int y, int z, std::uint8_t fill = 0) {
    origin = corner;
    cell = cell_size;
    nx = x;
    ny = y;
    nz = z;
    value.assign(std::size_t(x) * y * z, fill);
  }
  bool inside(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz; }
  std::size_t index(int i, int j, int k) const { return (std::size_t(k) * ny + j) * nx + i; }
  std::uint8_t& at(int i, int j, int k) { return value[index(i, j, k)]; }
  std::uint8_t at(int i, int j, int k) const { return value[index(i, j, k)]; }
  // 0 outside the box.
  std::uint8_t get(int i, int j, int k) const { return inside(i, j, k) ? value[index(i, j, k)] : 0; }
  Eigen::Vector3f centre(int i, int j, int k) const {
    return origin + cell * Eigen::Vector3f(float(i) + 0.5F, float(j) + 0.5F, float(k) + 0.5F);
  }
  // Calls f(index) for each of the up to six cells sharing a face with cell `idx`.
  template <class F>
  void for_each_face_neighbour(std::size_t idx, F&& f) const {
    const std::size_t sx = std::size_t(nx), sxy = std::size_t(nx) * std::size_t(ny);
    const int i = int(idx % sx), j = int((idx / sx) % std::size_t(ny)), k = int(idx / sxy);
    if (i > 0) f(idx - 1);
    if (i + 1 < nx) f(idx + 1);
    if (j > 0) f(idx - sx);
    if (j + 1 < ny) f(idx + sx);
    if (k > 0) f(idx - sxy);
    if (k + 1 < nz) f(idx + sxy);
  }
  // The cell holding `p` (may lie outside the box).
  Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f f = (p - origin) / cell;
    return {int(std::floor(f.x())), int(std::floor(f.y())), int(std::floor(f.z()))};
  }
};

}  // namespace flyco::prediction
