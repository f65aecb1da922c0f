// SPDX-License-Identifier: Apache-2.0
#pragma once
// The local normalisation of paper Eq. 5: target points and the camera translation are moved
// to the target's centroid and divided by its scale, so the predictor sees every target at
// unit size; the inverse brings its output back to the metric world frame.
//
// Scale here is the radius of the sampled target about its centroid (the paper leaves s_tar
// open), so every normalised input point lies in the unit ball.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace flyco::prediction {

struct Normalisation {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // m, world ENU
  double scale = 1.0;                                  // m per normalised unit, > 0

  Eigen::Vector3f to_local(const Eigen::Vector3d& world) const { return ((world - centroid) / scale).cast<float>(); }
  Eigen::Vector3d to_world(const Eigen::Vector3f& local) const { return local.cast<double>() * scale + centroid; }
  // A camera pose: the rotation is unchanged, the translation moves like a point.
  Eigen::Isometry3d to_local(const Eigen::Isometry3d& world_from_camera) const {
    Eigen::Isometry3d local = world_from_camera;
    local.translation() = (world_from_camera.translation() - centroid) / scale;
    return local;
  }
  Eigen::Isometry3d to_world(const Eigen::Isometry3d& local_from_camera) const {
    Eigen::Isometry3d world = local_from_camera;
    world.translation() = local_from_camera.translation() * scale + centroid;
    return world;
  }
};

}  // namespace flyco::prediction
