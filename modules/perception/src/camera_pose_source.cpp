// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/camera_pose_source.hpp"

#include <cmath>

namespace flyco::perception {
namespace {

// Rotation of the gimbal's camera head in the horizon frame whose x is the drone's nose: yaw
// about z (up), pitch about y (left; FLU, so a positive angle tilts x down: pitch down is
// negative in the HAL, hence -pitch), roll about x.
Eigen::Quaterniond gimbal_rotation(double pitch, double yaw, double roll) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

// Optical axes (x right, y down, z forward) expressed in a FLU frame.
Eigen::Matrix3d optical_in_flu() {
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitY();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  return r;
}

double heading_of(const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d nose = attitude * Eigen::Vector3d::UnitX();
  return std::atan2(nose.y(), nose.x());
}

// Heading x gimbal head x optical axes; the lever arm turns with the whole body.
Eigen::Isometry3d compose(const mapping::Pose& body, const Eigen::Quaterniond& gimbal, const CameraMount& mount) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond head = Eigen::Quaterniond(Eigen::AngleAxisd(heading_of(body.attitude), Eigen::Vector3d::UnitZ())) * gimbal;
  t.linear() = head.toRotationMatrix() * optical_in_flu();
  t.translation() = body.position + body.attitude * mount.offset_in_body;
  return t;
}

}  // namespace

Eigen::Isometry3d camera_in_world(const mapping::Pose& body, double gimbal_pitch, double gimbal_yaw, double gimbal_roll,
                                  const CameraMount& mount) {
  return compose(body, gimbal_rotation(gimbal_pitch, gimbal_yaw, gimbal_roll), mount);
}

CameraPoseSource::CameraPoseSource(const mapping::PoseSource& body, CameraMount mount,
                                   mapping::PoseHistoryConfig gimbal_history)
    : body_(body), mount_(mount), gimbal_(gimbal_history) {}

bool CameraPoseSource::add_gimbal(const hal::GimbalAttitude& a) {
  if (!a.valid) {
    ++invalid_gimbal_samples_;
    return false;
  }
  mapping::Pose p;
  p.t = a.t_sample;
  p.attitude = gimbal_rotation(a.pitch, a.yaw, a.roll);  // non-finite angles: refused by the history
  return gimbal_.push(p);
}

mapping::PoseLookup CameraPoseSource::view_at(platform::Nanos t, const hal::CameraIntrinsics& intrinsics,
                                              CameraView& out) const {
  mapping::Pose body, gimbal;
  if (const mapping::PoseLookup r = body_.pose_at(t, body); r != mapping::PoseLookup::kOk) return r;
  if (const mapping::PoseLookup r = gimbal_.pose_at(t, gimbal); r != mapping::PoseLookup::kOk) return r;
  out.intrinsics = intrinsics;
  out.world_from_camera = compose(body, gimbal.attitude, mount_);
  return mapping::PoseLookup::kOk;
}

}  // namespace flyco::perception
