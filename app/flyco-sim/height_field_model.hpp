// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two-stage baseline's model of what its first pass saw (the Plan3D paradigm plans its
// coverage on a coarse 2.5D reconstruction from that pass): a height field over the target's
// points, each column of `cell` filled from the lowest point up to its highest, columns with
// no point that the outside cannot reach (a roof the low pass never saw, inside its walls)
// filled to the mean height of the rest, meshed watertight by the predictor's solid mesher.
#include <vector>

#include <Eigen/Core>

#include "flyco/planning/surface_mesh.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::sim_app {

// Errors: no finite point, or an extent of more than `max_columns` columns a side.
platform::Status height_field_mesh(const std::vector<Eigen::Vector3f>& points, float cell, planning::SurfaceMesh& out,
                                   int max_columns = 400);

}  // namespace flyco::sim_app
