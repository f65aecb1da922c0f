// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which camera frames become delivered images. Photogrammetry wants overlapping stills of the
// target from many places, not a 10 Hz video of it: a frame is kept when the target fills
// enough of it and the camera has moved a baseline, or turned its optical axis, since the last
// kept image. At the scan distances (4-8 m, 84 degree field) a 1 m baseline keeps about 90%
// overlap between neighbours, which is what tie-point matching needs.
#include <Eigen/Geometry>

#include "flyco/platform/status.hpp"

namespace flyco::delivery {

struct CaptureConfig {
  double min_baseline_m = 1.0;      // camera centre moved at least this far since the last kept image
  double min_rotation_deg = 12.0;   // or its optical axis turned at least this much
  double min_target_share = 0.01;   // of the image's pixels in the target mask
  int max_images = 5000;            // storage guard: later frames are counted, not written
};

platform::Status validate(const CaptureConfig& config);

class CapturePolicy {
 public:
  explicit CapturePolicy(CaptureConfig config) : config_(config) {}

  // True when this frame should be kept. A pose with a non-finite entry never is.
  bool wants(const Eigen::Isometry3d& world_from_camera, double target_share) const;
  // The frame was kept (written): its pose becomes the reference for the next. Separate from
  // wants() so a frame that failed to store does not block the next one.
  void kept(const Eigen::Isometry3d& world_from_camera);
  // wants() and, when it does, kept(): for a reader that follows the rule without storing
  // anything, such as the onboard camera record taking the views the recorder delivers.
  bool take(const Eigen::Isometry3d& world_from_camera, double target_share) {
    if (!wants(world_from_camera, target_share)) return false;
    kept(world_from_camera);
    return true;
  }

  int kept_count() const { return kept_; }
  const CaptureConfig& config() const { return config_; }

 private:
  CaptureConfig config_;
  bool have_last_ = false;
  Eigen::Vector3d last_centre_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_axis_ = Eigen::Vector3d::UnitZ();
  int kept_ = 0;
};

}  // namespace flyco::delivery
