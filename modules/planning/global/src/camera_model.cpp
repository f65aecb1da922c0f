// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/camera_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace flyco::planning {
namespace {

// Occlusion rays stop this short of the surface point, so that the triangles around it do not
// count as hiding it.
constexpr float kSurfaceMargin = 0.05F;  // m

}  // namespace

Viewpoint aim(const Eigen::Vector3f& position, const Eigen::Vector3f& direction, const CameraModel& camera) {
  Viewpoint vp;
  vp.position = position;
  const Eigen::Vector3f d = direction.normalized();
  vp.pitch = std::clamp(std::asin(std::clamp(d.z(), -1.0F, 1.0F)), camera.pitch_min, camera.pitch_max);
  // Straight down the yaw is free; keep it zero rather than whatever atan2 makes of rounding.
  vp.yaw = std::hypot(d.x(), d.y()) > 1e-6F ? std::atan2(d.y(), d.x()) : 0.0F;
  return vp;
}

ViewFrustum::ViewFrustum(const Viewpoint& vp, const CameraModel& camera)
    : origin_(vp.position),
      forward_(view_direction(vp.pitch, vp.yaw)),
      right_(std::sin(vp.yaw), -std::cos(vp.yaw), 0.0F),
      tan_half_h_(std::tan(0.5F * camera.hfov)),
      tan_half_v_(std::tan(0.5F * camera.vfov)),
      min_range_sq_(camera.min_range * camera.min_range),
      max_range_sq_(camera.max_range * camera.max_range),
      cos_incidence_(std::cos(camera.max_incidence)) {
  up_ = right_.cross(forward_);
}

bool ViewFrustum::admits(const Eigen::Vector3f& point, const Eigen::Vector3f& normal) const {
  const Eigen::Vector3f d = point - origin_;
  const float dist_sq = d.squaredNorm();
  if (dist_sq > max_range_sq_ || dist_sq < min_range_sq_) return false;
  // The surface must face the camera within the incidence limit: -d . n >= |d| cos(limit).
  const float facing = -d.dot(normal);
  if (facing <= 0 || facing * facing < dist_sq * cos_incidence_ * cos_incidence_) return false;
  const float z = d.dot(forward_);
  if (z <= 0) return false;
  return std::abs(d.dot(right_)) <= z * tan_half_h_ && std::abs(d.dot(up_)) <= z * tan_half_v_;
}

bool ViewFrustum::sees(const Eigen::Vector3f& point, const Eigen::Vector3f& normal, const TriangleBvh& bvh) const {
  return admits(point, normal) && !bvh.segment_blocked(origin_, point, kSurfaceMargin);
}

}  // namespace flyco::planning
