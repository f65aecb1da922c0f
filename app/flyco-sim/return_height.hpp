// SPDX-License-Identifier: Apache-2.0
#pragma once
// The way home and the structure: how high it flies (the mission's return height, or higher
// where the structure is taller), and whether a landing where the aircraft is would put it
// on the structure. The return climbs where it is, then flies straight across; at a fixed
// 6 m it once met the house row's 7.7 m ridge, made no progress home for a minute, and the
// failsafe landed the drone where it hovered: on the roof.
#include <Eigen/Core>
#include <span>

namespace flyco::sim_app {

// m: at least `floor_m`, and `clearance_m` above the highest point of `structure` (the newest
// predicted surface; non-finite points are skipped).
double return_height(double floor_m, std::span<const Eigen::Vector3f> structure, double clearance_m);

// Some point of `structure` lies below `drone` within `radius_m` horizontally: a landing here
// would come down on it (mission::MissionInputs::over_structure).
bool over_structure(const Eigen::Vector3d& drone, std::span<const Eigen::Vector3f> structure, double radius_m);

}  // namespace flyco::sim_app
