// SPDX-License-Identifier: Apache-2.0
#pragma once
// The occupancy map the mapping unit tests integrate into: a 12.8 x 12.8 x 6.4 m window at the
// default 0.1 m, small enough to build per test.
#include "flyco/mapping/occupancy_map.hpp"

namespace flyco::mapping::test {

inline OccupancyMapConfig small_window() {
  OccupancyMapConfig c;
  c.size_voxels = {128, 128, 64};
  return c;
}

}  // namespace flyco::mapping::test
