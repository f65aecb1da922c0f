// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the camera was when a frame was exposed: the drone's pose and the gimbal's angles, each
// interpolated at the frame's own time stamp from its history, composed with the camera's
// mounting (paper, "Prompt-grounded Scene Perception": projection uses the intrinsics, the
// camera-LiDAR extrinsics, the gimbal angles at the frame's time and the drone pose).
//
// The gimbal is stabilised: pitch and roll are relative to the horizon and yaw to the drone's
// nose (DJI's convention, hal/gimbal.hpp), so the camera turns with the drone's heading only;
// the lever arm from the body origin to the gimbal turns with the full body attitude. The
// LiDAR's extrinsics enter through the body frame: LiDAR points reach perception deskewed into
// the world (mapping::ScanAssembler), so camera and LiDAR meet in world coordinates.
#include "flyco/hal/gimbal.hpp"
#include "flyco/mapping/pose_history.hpp"
#include "flyco/perception/camera_view.hpp"

namespace flyco::perception {

struct CameraMount {
  Eigen::Vector3d offset_in_body = Eigen::Vector3d::Zero();  // gimbal pivot, m, body FLU
};

// The optical frame in the world for a body pose and gimbal angles (rad; pitch down negative).
Eigen::Isometry3d camera_in_world(const mapping::Pose& body, double gimbal_pitch, double gimbal_yaw, double gimbal_roll,
                                  const CameraMount& mount);

class CameraPoseSource {
 public:
  CameraPoseSource(const mapping::PoseSource& body, CameraMount mount, mapping::PoseHistoryConfig gimbal_history = {});

  // Gimbal feedback, in time order. Samples the driver marks invalid are refused and counted
  // here; non-finite or out-of-order ones by the history.
  bool add_gimbal(const hal::GimbalAttitude& attitude);

  // The view at exposure time `t`; the failing source's reason otherwise.
  mapping::PoseLookup view_at(platform::Nanos t, const hal::CameraIntrinsics& intrinsics, CameraView& out) const;

  const mapping::PoseHistory& gimbal_history() const { return gimbal_; }
  std::uint64_t invalid_gimbal_samples() const { return invalid_gimbal_samples_; }

 private:
  const mapping::PoseSource& body_;
  CameraMount mount_;
  // The gimbal's angles as a rotation (yaw about up, then pitch, then roll), so that the
  // history's spherical interpolation applies to them as to the body's attitude.
  mapping::PoseHistory gimbal_;
  std::uint64_t invalid_gimbal_samples_ = 0;
};

}  // namespace flyco::perception
