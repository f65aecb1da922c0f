// SPDX-License-Identifier: Apache-2.0
// The control cores on their own: the observer finds a constant disturbance at its bandwidth,
// the PID's integral does not wind up against a saturated command, and the tracker never asks
// for more than its speed, climb-rate and yaw-rate limits.
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/control/linear_eso.hpp"
#include "flyco/control/pid_axis.hpp"
#include "flyco/control/trajectory_tracker.hpp"

namespace flyco::control {
namespace {

TEST(LinearEso, EstimatesAConstantDisturbanceWithinAFewTimeConstants) {
  // p' = u + f with f = 0.4 m/s and a commanded u that keeps changing.
  LinearEso eso(3.0);
  eso.reset(0.0);
  double p = 0;
  const double dt = 0.02, f = 0.4;
  for (int k = 0; k < 150; ++k) {  // 3 s: 9 time constants of the 3 rad/s observer
    const double u = 0.3 * std::sin(0.5 * k * dt);
    eso.update(p, u, dt);
    p += dt * (u + f);
  }
  EXPECT_NEAR(eso.disturbance(), f, 0.01);
  EXPECT_NEAR(eso.position(), p, 0.01);
}

TEST(PidAxis, IntegralNeitherWindsUpAgainstSaturationNorPassesItsClamp) {
  PidGains gains;
  gains.kp = 0, gains.kd = 0, gains.ki = 1.0, gains.max_integral = 0.5;
  PidAxis pid(gains);
  for (int k = 0; k < 100; ++k) pid.integrate(1.0, 0.02, +1);  // clipped high, error pushing higher
  EXPECT_EQ(pid.integral_term(), 0.0);
  EXPECT_EQ(pid.output(1.0, 0), 0.0);
  for (int k = 0; k < 100; ++k) pid.integrate(-1.0, 0.02, +1);  // error pulling back: it may integrate
  EXPECT_LT(pid.integral_term(), 0.0);
  for (int k = 0; k < 1000; ++k) pid.integrate(-1.0, 0.02, 0);
  EXPECT_NEAR(pid.integral_term(), -0.5, 1e-12) << "clamped at max_integral";
}

TEST(TrajectoryTracker, CommandsStayWithinTheirLimitsHoweverFarTheReference) {
  TrackerConfig config;
  TrajectoryTracker tracker(config);
  tracker.reset(Eigen::Vector3d::Zero());
  planning::TrajectorySample far;
  far.position = {50, -40, 30};
  far.velocity = {1, 0, 1};
  far.heading = 3.0;
  far.heading_rate = 2.0;
  far.pitch = -3.0;  // beyond the gimbal's -100 deg
  for (int k = 0; k < 200; ++k) {
    const ControlCommand c = tracker.update(far, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.02);
    const hal::Vec3& v = c.velocity.velocity;
    EXPECT_LE(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z), config.max_speed + 1e-12);
    EXPECT_LE(std::abs(v.z), config.max_climb_rate + 1e-12);
    EXPECT_LE(std::abs(c.velocity.yaw_rate), config.max_yaw_rate + 1e-12);
    EXPECT_GE(c.gimbal_pitch, config.gimbal.pitch_min);
    EXPECT_TRUE(c.saturated);
  }
  // And the integral did not wind up meanwhile: on the reference, the command is the feedforward.
  planning::TrajectorySample here;
  here.velocity = {0.5, 0, 0};
  TrackerConfig plain = config;
  plain.use_observer = false;
  TrajectoryTracker fresh(plain);
  fresh.reset(Eigen::Vector3d::Zero());
  for (int k = 0; k < 200; ++k) (void)fresh.update(far, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.02);
  const ControlCommand c = fresh.update(here, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0, 0), 0.0, 0.02);
  EXPECT_NEAR(c.velocity.velocity.x, 0.5, 1e-9) << "no wound-up integral";
}

}  // namespace
}  // namespace flyco::control
