// SPDX-License-Identifier: Apache-2.0
#pragma once
// One camera frame's projection: pinhole intrinsics and the optical frame's pose in the world
// at the frame's exposure time (drone pose x gimbal angles x camera-LiDAR extrinsics, composed
// by the caller at that time stamp: see PerceptionInputs in cross_modal_refiner.hpp).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "flyco/hal/camera.hpp"

namespace flyco::perception {

struct CameraView {
  hal::CameraIntrinsics intrinsics;
  // Optical frame (x right, y down, z forward) -> world ENU.
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();

  // Projects world points into this view; made once per frame for loops over many points, so
  // the world-to-camera transform is inverted once rather than per point.
  struct Projector {
    Eigen::Isometry3d camera_from_world;
    hal::CameraIntrinsics intrinsics;
    // Pixel of a world point and its depth along the optical axis; false when behind the
    // camera, nearer than `min_depth`, or outside the image.
    bool project(const Eigen::Vector3f& world, cv::Point2f& pixel, float& depth, float min_depth = 0.2F) const {
      const Eigen::Vector3d c = camera_from_world * world.cast<double>();
      if (c.z() < min_depth) return false;
      const double u = intrinsics.fx * c.x() / c.z() + intrinsics.cx;
      const double v = intrinsics.fy * c.y() / c.z() + intrinsics.cy;
      if (!(u >= 0 && v >= 0 && u < intrinsics.width && v < intrinsics.height)) return false;
      pixel = {float(u), float(v)};
      depth = float(c.z());
      return true;
    }
  };
  Projector projector() const { return {world_from_camera.inverse(Eigen::Isometry), intrinsics}; }
  // One point: see Projector::project.
  bool project(const Eigen::Vector3f& world, cv::Point2f& pixel, float& depth, float min_depth = 0.2F) const {
    return projector().project(world, pixel, depth, min_depth);
  }
  // Unit viewing direction of the optical axis in the world.
  Eigen::Vector3d axis() const { return world_from_camera.linear().col(2); }
  bool valid() const {
    return intrinsics.width > 0 && intrinsics.height > 0 && intrinsics.fx > 0 && intrinsics.fy > 0 &&
           world_from_camera.matrix().allFinite();
  }
};

}  // namespace flyco::perception
