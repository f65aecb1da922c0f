// SPDX-License-Identifier: Apache-2.0
#pragma once
// Values kept per world cell and facing of a surface (the normal's nearest of the six axis
// directions), so that what is known about a patch of surface outlives the prediction whose
// coverage targets produced it: the next prediction's targets fall near, not on, the old ones.
// A lookup visits the cells next to a point whose facing is within an angle of its normal; the
// facing keeps the far side of a thin wall apart from the near side.
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>

namespace flyco::planning {

template <typename Value>
class FacingCellMap {
 public:
  explicit FacingCellMap(float cell) : cell_(cell) {}

  // The value of the cell and facing `p` with `normal` falls in (value-initialised when new).
  Value& at(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) { return cells_[key(cell_of(p), facing_of(normal))]; }

  // Calls visit(value) for each value in the cells within `reach` cells of `p`'s on every axis
  // (the 27 round it for 1) whose facing is within acos(cos_max) of `normal`, until it returns true.
  template <typename Visit>
  void visit_near(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, float cos_max, Visit&& visit, int reach = 1) const {
    const Eigen::Vector3i c = cell_of(p);
    for (int f = 0; f < 6; ++f) {
      if (facing_direction(f).dot(normal) < cos_max) continue;
      for (int dz = -reach; dz <= reach; ++dz)
        for (int dy = -reach; dy <= reach; ++dy)
          for (int dx = -reach; dx <= reach; ++dx) {
            const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz), f));
            if (it != cells_.end() && visit(it->second)) return;
          }
    }
  }

  std::size_t size() const { return cells_.size(); }
  void clear() { cells_.clear(); }

 private:
  // The six axis directions a facing is one of: +x, -x, +y, -y, +z, -z.
  static int facing_of(const Eigen::Vector3f& n) {
    Eigen::Index axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    return 2 * int(axis) + (n[axis] < 0 ? 1 : 0);
  }
  static Eigen::Vector3f facing_direction(int f) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    d[f / 2] = (f % 2) != 0 ? -1.0F : 1.0F;
    return d;
  }
  // 20 bits a coordinate (cells of 0.35 m reach 180 km either way), 3 for the facing.
  static std::uint64_t key(const Eigen::Vector3i& c, int facing) {
    const auto field = [](int v) { return std::uint64_t(std::int64_t(v) + (1 << 19)) & 0xFFFFF; };
    return field(c.x()) | (field(c.y()) << 20) | (field(c.z()) << 40) | (std::uint64_t(facing) << 60);
  }
  Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const { return (p / cell_).array().floor().cast<int>(); }

  float cell_;
  std::unordered_map<std::uint64_t, Value> cells_;
};

}  // namespace flyco::planning
