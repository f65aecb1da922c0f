// SPDX-License-Identifier: Apache-2.0
#pragma once
// Trajectory tracking for a velocity-commanded multicopter (paper, Implementation Details:
// "PID + ESO"). Per position axis:
//   u = v_ref + tau a_ref + PID(p_ref - p, v_ref - v) - f_hat
// where tau a_ref anticipates the flight controller's first-order velocity lag and f_hat is the
// linear ESO's estimate of what else moves the aircraft (wind above all). The command is
// saturated (speed, climb rate) with conditional integration so the integral does not wind up,
// and the heading and gimbal follow the trajectory's pitch and heading channels: the airframe
// turns towards the heading (yaw rate, saturated) and the gimbal takes up the difference, so
// the camera looks where the trajectory says even while the airframe is still turning.
#include <Eigen/Core>
#include <array>

#include "flyco/control/linear_eso.hpp"
#include "flyco/control/pid_axis.hpp"
#include "flyco/hal/flight_controller.hpp"
#include "flyco/hal/gimbal.hpp"
#include "flyco/planning/local_trajectory.hpp"

namespace flyco::control {

struct TrackerConfig {
  PidGains position;
  bool use_observer = true;          // false: plain PID (the baseline of the wind test)
  // rad/s, both ESO poles. Higher cancels gusts faster (6 rad/s halves the simulator's gust
  // error against PID alone) but passes more position noise into the command; the simulator's
  // telemetry has none, a real GNSS/VIO position has, so this stays moderate.
  double observer_bandwidth = 4.0;
  double lag_feedforward = 0.3;      // s, the flight controller's velocity time constant
  // m/s: the command's largest norm. The trajectory itself stays within 1 m/s; the margin lets
  // the controller catch up after a gust without ever asking the aircraft for more than this.
  double max_speed = 1.5;
  double max_climb_rate = 1.0;       // m/s, up or down
  double heading_gain = 1.5;         // 1/s
  double max_yaw_rate = 45.0 * M_PI / 180.0;  // rad/s
  hal::GimbalLimits gimbal;
};

struct ControlCommand {
  hal::VelocityCommand velocity;  // world ENU, yaw rate CCW
  double gimbal_pitch = 0;        // rad, down negative
  double gimbal_yaw = 0;          // rad, relative to the aircraft's nose
  bool saturated = false;         // the velocity command was clipped
};

class TrajectoryTracker {
 public:
  explicit TrajectoryTracker(TrackerConfig config = {});

  // Forget integrals and observer state; the observer starts at `position`.
  void reset(const Eigen::Vector3d& position);
  // One control step of dt seconds. `yaw`: the airframe's heading (rad, CCW from east).
  ControlCommand update(const planning::TrajectorySample& reference, const Eigen::Vector3d& position,
                        const Eigen::Vector3d& velocity, double yaw, double dt);

  Eigen::Vector3d disturbance() const;  // m/s, the observer's estimate (zero without it)
  const TrackerConfig& config() const { return config_; }

 private:
  TrackerConfig config_;
  std::array<PidAxis, 3> pid_;
  std::array<LinearEso, 3> eso_;
  Eigen::Vector3d applied_ = Eigen::Vector3d::Zero();  // the last command, what the observer saw applied
};

}  // namespace flyco::control
