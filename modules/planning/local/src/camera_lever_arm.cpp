// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/camera_lever_arm.hpp"

#include <cmath>

namespace flyco::planning {

void move_viewpoints_to_body(const GlobalPath& route, const Eigen::Vector3d& camera_in_body, GlobalPath& body_route) {
  body_route.t_pub = route.t_pub;
  body_route.cycle = route.cycle;
  body_route.count = route.count;
  body_route.truncated = route.truncated;
  for (std::size_t i = 0; i < route.count && i < GlobalPath::kCapacity; ++i) {
    GlobalPathPoint p = route.points[i];
    if (p.viewpoint >= 0) {
      // The arm in the world for this heading (yaw about up; x forward, y left, z up).
      const double c = std::cos(double(p.yaw)), s = std::sin(double(p.yaw));
      p.x = float(double(p.x) - (c * camera_in_body.x() - s * camera_in_body.y()));
      p.y = float(double(p.y) - (s * camera_in_body.x() + c * camera_in_body.y()));
      p.z = float(double(p.z) - camera_in_body.z());
    }
    body_route.points[i] = p;
  }
}

}  // namespace flyco::planning
