// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "flyco/hal/sim/world.hpp"

namespace flyco::test {

// An axis-aligned box as 12 triangles.
inline hal::sim::TriangleMesh box(float x0, float y0, float z0, float x1, float y1, float z1) {
  hal::sim::TriangleMesh m;
  m.vertices = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  m.colours.assign(12, {200, 50, 50});
  return m;
}

}  // namespace flyco::test
