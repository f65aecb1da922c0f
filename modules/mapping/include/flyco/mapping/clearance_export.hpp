// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fills the local planner's clearance grid (flyco/topics/clearance_grid.hpp) from the map and
// its distance field: the grid's box is centred on `centre` (the drone), and every cell gets
// the field's distance at its centre and whether the map ever observed that point. Runs on the
// mapping thread after a scan is integrated; allocates nothing.
#include "flyco/mapping/distance_field.hpp"
#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/topics/clearance_grid.hpp"

namespace flyco::mapping {

void export_clearance(const OccupancyMap& map, const DistanceField& field, const Eigen::Vector3f& centre,
                      topics::ClearanceGrid& grid);

}  // namespace flyco::mapping
