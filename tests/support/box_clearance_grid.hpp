// SPDX-License-Identifier: Apache-2.0
#pragma once
// Clearance grids for tests and benches, built from axis-aligned boxes of obstacle: each cell's
// clearance is the exact distance from its centre to the nearest box, as a distance field would
// give it, and a predicate says which cells the map has observed.
#include <algorithm>
#include <functional>
#include <vector>

#include "flyco/topics/clearance_grid.hpp"

namespace flyco::test {

struct ObstacleBox {
  Eigen::Vector3f lo, hi;
};

// Places `grid` round `centre` and sets every cell; `observed` null: all observed.
inline void fill_from_boxes(topics::ClearanceGrid& grid, const Eigen::Vector3f& centre, const std::vector<ObstacleBox>& boxes,
                            const std::function<bool(const Eigen::Vector3f&)>& observed = nullptr) {
  grid.place(centre);
  for (int z = 0; z < grid.size().z(); ++z)
    for (int y = 0; y < grid.size().y(); ++y)
      for (int x = 0; x < grid.size().x(); ++x) {
        const Eigen::Vector3f p = grid.cell_centre(x, y, z);
        float clearance = 30.0F;
        for (const ObstacleBox& b : boxes) clearance = std::min(clearance, (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0F).norm());
        grid.set(x, y, z, clearance, observed == nullptr || observed(p));
      }
}

}  // namespace flyco::test
