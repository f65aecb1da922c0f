// SPDX-License-Identifier: Apache-2.0
#pragma once
// The gimbal camera as the coverage record sees it, for tests and benches: 640 x 360 px with an
// 84 degree horizontal field, placed at `eye` with its optical axis on `target` (image x right,
// y down, z forward; the image's top edge level).
#include <cmath>

#include <Eigen/Geometry>

#include "flyco/planning/camera_coverage_record.hpp"

namespace flyco::test {

inline planning::PinholeView pinhole_towards(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  planning::PinholeView v;
  const Eigen::Vector3d axis = (target - eye).normalized();
  const Eigen::Vector3d right = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
  v.world_from_camera.linear().col(0) = right;
  v.world_from_camera.linear().col(1) = axis.cross(right);
  v.world_from_camera.linear().col(2) = axis;
  v.world_from_camera.translation() = eye;
  v.width = 640;
  v.height = 360;
  v.fx = v.fy = 320.0 / std::tan(42.0 * M_PI / 180.0);
  v.cx = 320;
  v.cy = 180;
  return v;
}

}  // namespace flyco::test
