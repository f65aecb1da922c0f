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

// A 6 x 6 x 5 m house of 0.3 m walls and roof on x, y in [0, 6], with an opening in its west
// wall (x = 0) at y in [y0, y1], z in [z0, z1]; no floor of its own.
inline std::vector<ObstacleBox> house(float y0, float y1, float z0, float z1) {
  const float t = 0.3F;
  return {{{0, 0, 0}, {6, t, 5}},          {{0, 6 - t, 0}, {6, 6, 5}},   {{6 - t, 0, 0}, {6, 6, 5}},
          {{0, 0, 5 - t}, {6, 6, 5}},      {{0, 0, 0}, {t, y0, 5}},      {{0, y1, 0}, {t, 6, 5}},
          {{0, y0, 0}, {t, y1, z0}},       {{0, y0, z1}, {t, y1, 5}}};
}

// Mapped ground round the house: its top at z = 0.
inline const ObstacleBox kTestGround{{-20, -20, -0.3F}, {20, 20, 0}};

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
