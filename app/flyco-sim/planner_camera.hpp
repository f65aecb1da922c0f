// SPDX-License-Identifier: Apache-2.0
#pragma once
// The global planner's frustum from the simulated camera's: each field of view less
// kPlannerEdgeMarginDeg on either side, so that a target the planner counts at the edge of a
// viewpoint's image is in the real frame too, after gimbal lag and tracking error. (The
// planner's default frustum, 75 x 55 degrees, is taller than the default scene's 84 degree
// 16:9 image, 53.7 degrees: the drone flew to one viewpoint for 90 s, its targets never seen.)
#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/planning/camera_model.hpp"

namespace flyco::sim_app {

inline constexpr double kPlannerEdgeMarginDeg = 4.5;

// `model`'s ranges, incidence and gimbal limits are kept; its fields of view replaced.
planning::CameraModel planner_camera(const hal::sim::CameraSimConfig& camera, planning::CameraModel model);

}  // namespace flyco::sim_app
