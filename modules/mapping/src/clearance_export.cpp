// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/clearance_export.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::mapping {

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
  Eigen::Vector3i v;
  for (int z = 0; z < n.z(); ++z) {
    v.z() = first.z() + stride * z;
    for (int y = 0; y < n.y(); ++y) {
      v.y() = first.y() + stride * y;
      for (int x = 0; x < n.x(); ++x) {
        v.x() = first.x() + stride * x;
        // Outside the map's window the field knows nothing: no obstacle seen, nothing observed.
        grid.set(x, y, z, field.voxel_distance(v), map.voxel_state(v) != VoxelState::kUnknown);
      }
    }
  }
}

}  // namespace flyco::mapping
