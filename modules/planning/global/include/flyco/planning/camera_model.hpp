// SPDX-License-Identifier: Apache-2.0
#pragma once
// The camera as the global planner sees it: a 5-DoF viewpoint (position, gimbal pitch, yaw; the
// paper's vp = {px, py, pz, theta, phi}) and when it counts a surface point as seen: inside the
// frustum, within the viewing range, at no more than the incidence limit from the surface's
// outward normal, and in line of sight past the mesh.
#include <Eigen/Core>
#include <cmath>

#include "flyco/planning/triangle_bvh.hpp"

namespace flyco::planning {

// The incidence the planner plans viewpoints for and the coverage record credits: the paper's
// 70 degree completeness measure less a margin for the error of the predicted surface's normals.
// At 70, a roof predicted a few degrees flatter than it is counted views that graze the real one
// at 70-77 degrees as seen, and the mission landed with that roof slope unrecalled.
inline constexpr float kPlannedIncidenceDeg = 60.0F;

struct CameraModel {
  float hfov = 75.0F * float(M_PI) / 180.0F;  // rad, full horizontal field of view
  float vfov = 55.0F * float(M_PI) / 180.0F;  // rad, full vertical
  float min_range = 0.5F;                     // m
  float max_range = 8.0F;                     // m
  float max_incidence = kPlannedIncidenceDeg * float(M_PI) / 180.0F;  // rad, view ray to surface normal
  float pitch_min = -90.0F * float(M_PI) / 180.0F;     // rad, down negative (the gimbal's range,
  float pitch_max = 30.0F * float(M_PI) / 180.0F;      // kept inside its mechanical stops)
};

struct Viewpoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // m, world ENU
  float pitch = 0;  // rad, down negative
  float yaw = 0;    // rad, from +x towards +y
};

// Unit optical axis of a camera at (pitch, yaw).
inline Eigen::Vector3f view_direction(float pitch, float yaw) {
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

// The pitch and yaw that look along `direction`, pitch clamped to the gimbal's range.
Viewpoint aim(const Eigen::Vector3f& position, const Eigen::Vector3f& direction, const CameraModel& camera);

// Precomputed frustum of one viewpoint, for testing many points against it.
class ViewFrustum {
 public:
  ViewFrustum(const Viewpoint& vp, const CameraModel& camera);
  // Range, frustum and incidence only (no occlusion).
  bool admits(const Eigen::Vector3f& point, const Eigen::Vector3f& normal) const;
  // admits() and nothing of the mesh in between.
  bool sees(const Eigen::Vector3f& point, const Eigen::Vector3f& normal, const TriangleBvh& bvh) const;

 private:
  Eigen::Vector3f origin_, forward_, right_, up_;
  float tan_half_h_, tan_half_v_, min_range_sq_, max_range_sq_, cos_incidence_;
};

}  // namespace flyco::planning
