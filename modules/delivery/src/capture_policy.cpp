// SPDX-License-Identifier: Apache-2.0
#include "flyco/delivery/capture_policy.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace flyco::delivery {

platform::Status validate(const CaptureConfig& c) {
  const auto bad = [](const char* key, double v, const char* why) {
    return platform::Status::error("capture config: " + std::string(key) + " = " + std::to_string(v) + " " + why);
  };
  if (!(c.min_baseline_m >= 0 && std::isfinite(c.min_baseline_m))) return bad("min_baseline_m", c.min_baseline_m, "must be finite and >= 0");
  if (!(c.min_rotation_deg > 0 && c.min_rotation_deg <= 180)) return bad("min_rotation_deg", c.min_rotation_deg, "must be in (0, 180]");
  if (!(c.min_target_share >= 0 && c.min_target_share <= 1)) return bad("min_target_share", c.min_target_share, "must be in [0, 1]");
  if (c.max_images < 1) return bad("max_images", c.max_images, "must be >= 1");
  return platform::Status::ok();
}

bool CapturePolicy::wants(const Eigen::Isometry3d& world_from_camera, double target_share) const {
  if (!world_from_camera.matrix().allFinite() || !(target_share >= config_.min_target_share)) return false;
  if (kept_ >= config_.max_images) return false;
  if (have_last_) {
    const Eigen::Vector3d centre = world_from_camera.translation();
    const Eigen::Vector3d axis = world_from_camera.linear().col(2).normalized();  // optical z
    const double moved = (centre - last_centre_).norm();
    const double turned_deg = std::acos(std::clamp(axis.dot(last_axis_), -1.0, 1.0)) * 180.0 / M_PI;
    if (moved < config_.min_baseline_m && turned_deg < config_.min_rotation_deg) return false;
  }
  return true;
}

void CapturePolicy::kept(const Eigen::Isometry3d& world_from_camera) {
  have_last_ = true;
  last_centre_ = world_from_camera.translation();
  last_axis_ = world_from_camera.linear().col(2).normalized();
  ++kept_;
}

}  // namespace flyco::delivery
