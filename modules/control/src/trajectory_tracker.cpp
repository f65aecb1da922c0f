// SPDX-License-Identifier: Apache-2.0
#include "flyco/control/trajectory_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::control {

TrajectoryTracker::TrajectoryTracker(TrackerConfig config)
    : config_(config),
      pid_{PidAxis(config.position), PidAxis(config.position), PidAxis(config.position)},
      eso_{LinearEso(config.observer_bandwidth), LinearEso(config.observer_bandwidth), LinearEso(config.observer_bandwidth)} {}

void TrajectoryTracker::reset(const Eigen::Vector3d& position) {
  for (int a = 0; a < 3; ++a) {
    pid_[a].reset();
    eso_[a].reset(position[a]);
  }
  applied_.setZero();
}

Eigen::Vector3d TrajectoryTracker::disturbance() const {
  if (!config_.use_observer) return Eigen::Vector3d::Zero();
  return {eso_[0].disturbance(), eso_[1].disturbance(), eso_[2].disturbance()};
}

ControlCommand TrajectoryTracker::update(const planning::TrajectorySample& ref, const Eigen::Vector3d& position,
                                         const Eigen::Vector3d& velocity, double yaw, double dt) {
  Eigen::Vector3d wanted, error = ref.position - position;
  for (int a = 0; a < 3; ++a) {
    if (config_.use_observer) eso_[a].update(position[a], applied_[a], dt);
    wanted[a] = ref.velocity[a] + config_.lag_feedforward * ref.acceleration[a] +
                pid_[a].output(error[a], ref.velocity[a] - velocity[a]);
    if (config_.use_observer) wanted[a] -= eso_[a].disturbance();
  }
  // Saturation: climb rate first, then the whole speed, keeping the direction.
  Eigen::Vector3d command = wanted;
  command.z() = std::clamp(command.z(), -config_.max_climb_rate, config_.max_climb_rate);
  const double speed = command.norm();
  if (speed > config_.max_speed) command *= config_.max_speed / speed;
  ControlCommand out;
  for (int a = 0; a < 3; ++a) {
    const double clipped = wanted[a] - command[a];
    const int side = std::abs(clipped) > 1e-9 ? (clipped > 0 ? 1 : -1) : 0;
    pid_[a].integrate(error[a], dt, side);
    out.saturated = out.saturated || side != 0;
  }
  applied_ = command;
  out.velocity.velocity = {command.x(), command.y(), command.z()};

  const double heading_error = std::remainder(ref.heading - yaw, 2 * M_PI);
  out.velocity.yaw_rate =
      std::clamp(ref.heading_rate + config_.heading_gain * heading_error, -config_.max_yaw_rate, config_.max_yaw_rate);
  out.gimbal_pitch = std::clamp(ref.pitch, config_.gimbal.pitch_min, config_.gimbal.pitch_max);
  out.gimbal_yaw = heading_error;
  return out;
}

}  // namespace flyco::control
