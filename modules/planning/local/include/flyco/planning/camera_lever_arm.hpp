// SPDX-License-Identifier: Apache-2.0
#pragma once
// The global planner places viewpoints for the camera; the local planner and the controller fly
// the body. The gimbal sits a lever arm away from the body origin (the flight controller's
// position reference), so a drone whose body reaches a viewpoint takes that view from up to a
// few decimetres off it: with the simulated airframe's 0.15 m forward, 0.25 m up, a target at
// the edge of the planned frame stayed out of the real one at every pass (the water tower's
// livelock, issue 8's notes). This moves each viewpoint of a route to where the body must be
// for the camera to be at the viewpoint: viewpoint - R(heading) * arm.
//
// Only the heading turns the arm: at a viewpoint the multirotor hovers, and its tilt there (a
// few degrees) moves a 0.3 m arm by about a centimetre. The trajectory's heading is the
// camera's; the body turns towards it and the gimbal takes up the rest (control::
// TrajectoryTracker), so at a viewpoint the two agree. The route's other points (corners round
// obstacles, the way home) are places for the body already and stay where they are.
#include <Eigen/Core>

#include "flyco/planning/global_planning_stage.hpp"

namespace flyco::planning {

// `camera_in_body`: the gimbal's pivot in the body frame (FLU, m). `body_route` gets `route`'s
// points with every viewpoint moved; it may not be `route` itself.
void move_viewpoints_to_body(const GlobalPath& route, const Eigen::Vector3d& camera_in_body, GlobalPath& body_route);

}  // namespace flyco::planning
