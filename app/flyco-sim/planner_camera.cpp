// SPDX-License-Identifier: Apache-2.0
#include "planner_camera.hpp"

#include <cmath>

namespace flyco::sim_app {

planning::CameraModel planner_camera(const hal::sim::CameraSimConfig& camera, planning::CameraModel model) {
  const double margin = kPlannerEdgeMarginDeg * M_PI / 180.0;
  const double hfov = camera.horizontal_fov_deg * M_PI / 180.0;
  // Square pixels (the simulated camera's fx = fy).
  const double vfov = 2.0 * std::atan(std::tan(hfov / 2.0) * double(camera.height) / double(camera.width));
  model.hfov = float(hfov - 2.0 * margin);
  model.vfov = float(vfov - 2.0 * margin);
  return model;
}

}  // namespace flyco::sim_app
