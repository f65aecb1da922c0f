// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whether any camera no lower than a floor could see a surface point at all, by the incidence
// rule alone: some position between `min_range` and `max_range` from the point, at or above
// `lowest_camera` (m, world z), whose ray to the point is within `max_incidence` of its
// outward normal. Line of sight, the frustum and the gimbal's pitch are not asked: this only
// rules out what no flight can image, such as the underside of a floor a hand's width above
// the ground (the house row's outer mesh: 3.7 % of its area faces down between 0.3 and 1 m).
//
// The highest view direction within the incidence cone makes the angle
// max(0, angle(normal, up) - max_incidence) with the vertical, so the highest camera is at
// p.z + d cos(that angle), with d the largest range when that cosine is positive (the camera
// climbs as it backs off) and the smallest when it is negative (the camera must be below the
// point and is highest closest to it).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace flyco::planning {

struct CameraReach {
  float lowest_camera = 0;  // m, world z
  float max_incidence = 0;  // rad
  float min_range = 0;      // m
  float max_range = 0;      // m
};

// The highest a camera within the reach's ranges and incidence could see `p` from (m, world z),
// whatever its floor. `normal` unit, outward.
inline float highest_camera(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, const CameraReach& reach) {
  const float from_up = std::acos(std::clamp(normal.z(), -1.0F, 1.0F));
  const float rise = std::cos(std::max(0.0F, from_up - reach.max_incidence));
  return p.z() + rise * (rise >= 0 ? reach.max_range : reach.min_range);
}

inline bool seeable_from_above(const Eigen::Vector3f& p, const Eigen::Vector3f& normal, const CameraReach& reach) {
  return highest_camera(p, normal, reach) >= reach.lowest_camera;
}

}  // namespace flyco::planning
