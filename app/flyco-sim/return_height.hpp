// SPDX-License-Identifier: Apache-2.0
#pragma once
// The way home and the structure: how high it flies (the mission's return height, or higher
// where the structure is taller), and whether a landing where the aircraft is would put it
// on the structure. The return climbs where it is (or, under an overhang, first flies level out
// from under it toward home), then flies straight across; at a fixed
// 6 m it once met the house row's 7.7 m ridge, made no progress home for a minute, and the
// failsafe landed the drone where it hovered: on the roof.
#include <Eigen/Core>
#include <optional>
#include <span>

namespace flyco::sim_app {

// m: at least `floor_m`, and `clearance_m` above the highest point of `structure` (the newest
// predicted surface; non-finite points are skipped).
double return_height(double floor_m, std::span<const Eigen::Vector3f> structure, double clearance_m);

// Some point of `structure` lies below `drone` within `radius_m` horizontally: a landing here
// would come down on it (mission::MissionInputs::over_structure).
bool over_structure(const Eigen::Vector3d& drone, std::span<const Eigen::Vector3f> structure, double radius_m);

// Where the way home may start its climb when part of `structure` hangs over `drone` (a point
// of it above the drone within `overhead_m` horizontally: under a water tower's tank, between
// its legs): the first point, walking level from `drone` toward `home` (horizontal, m) in
// `step_m` steps, with no point of `structure` above it within `clear_m` horizontally. `drone`
// itself when nothing hangs over it (a wall beside it farther than `overhead_m` does not);
// nullopt when the walk reaches `home` still under it, or for non-finite input. A climb where
// the aircraft was met the tank: water tower seed 3 (issue 8, session 42) hovered 890 s under
// it, every path up blocked, until the battery's critical level landed it there.
std::optional<Eigen::Vector3d> way_out_from_under(const Eigen::Vector3d& drone, const Eigen::Vector2d& home,
                                                  std::span<const Eigen::Vector3f> structure, double overhead_m, double clear_m,
                                                  double step_m = 0.5);

}  // namespace flyco::sim_app
