// SPDX-License-Identifier: Apache-2.0
#include "flyco/mapping/clearance_export.hpp"

namespace flyco::mapping {

void export_clearance(const OccupancyMap& map, const DistanceField& field, const Eigen::Vector3f& centre,
                      topics::ClearanceGrid& grid) {
  grid.place(centre);
  const Eigen::Vector3i& n = grid.size();
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y)
      for (int x = 0; x < n.x(); ++x) {
        const Eigen::Vector3f p = grid.cell_centre(x, y, z);
        // Outside the map's window the field knows nothing: no obstacle seen, nothing observed.
        grid.set(x, y, z, field.distance(p), map.state(p) != VoxelState::kUnknown);
      }
}

}  // namespace flyco::mapping
