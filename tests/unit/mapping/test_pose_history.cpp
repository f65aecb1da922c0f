// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flyco/mapping/pose_history.hpp"

namespace flyco::mapping {
namespace {

using namespace std::chrono_literals;

Pose at(platform::Nanos t, double x, double yaw) {
  Pose p;
  p.t = t;
  p.position = {x, 0, 2};
  p.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

double yaw_of(const Pose& p) { return std::atan2(p.attitude.toRotationMatrix()(1, 0), p.attitude.toRotationMatrix()(0, 0)); }

TEST(PoseHistory, InterpolatesPositionAndAttitude) {
  PoseHistory h;
  ASSERT_TRUE(h.push(at(100ms, 0.0, 0.0)));
  ASSERT_TRUE(h.push(at(110ms, 0.1, 0.2)));
  Pose p;
  ASSERT_EQ(h.pose_at(105ms, p), PoseLookup::kOk);
  EXPECT_NEAR(p.position.x(), 0.05, 1e-9);
  EXPECT_NEAR(yaw_of(p), 0.1, 1e-9);
  // A little past the newest: carried on with the last velocity (10 m/s here).
  ASSERT_EQ(h.pose_at(115ms, p), PoseLookup::kOk);
  EXPECT_NEAR(p.position.x(), 0.15, 1e-9);
}

TEST(PoseHistory, RefusesWhatItCannotKnow) {
  PoseHistory h({.capacity = 4});
  Pose p;
  EXPECT_EQ(h.pose_at(0ms, p), PoseLookup::kNoData);
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(h.push(at(platform::Nanos(std::chrono::milliseconds(10 * i)), i, 0)));
  EXPECT_EQ(h.size(), 4U) << "the ring keeps the newest";
  EXPECT_EQ(h.pose_at(5ms, p), PoseLookup::kTooOld) << "a pose far in the past has been forgotten";
  EXPECT_EQ(h.pose_at(200ms, p), PoseLookup::kTooNew);
  // Bad input is refused and counted, and the history is untouched.
  Pose nan = at(60ms, std::numeric_limits<double>::quiet_NaN(), 0);
  EXPECT_FALSE(h.push(nan));
  EXPECT_FALSE(h.push(at(40ms, 0, 0))) << "not newer than the newest";
  EXPECT_EQ(h.counters().rejected_non_finite, 1U);
  EXPECT_EQ(h.counters().rejected_out_of_order, 1U);
  ASSERT_EQ(h.pose_at(45ms, p), PoseLookup::kOk);
  EXPECT_NEAR(p.position.x(), 4.5, 1e-9);
}

TEST(PoseHistory, DoesNotInterpolateAcrossAGap) {
  PoseHistory h;
  ASSERT_TRUE(h.push(at(0ms, 0, 0)));
  ASSERT_TRUE(h.push(at(1000ms, 10, 0)));  // a second without telemetry
  Pose p;
  EXPECT_EQ(h.pose_at(500ms, p), PoseLookup::kInGap);
  ASSERT_EQ(h.pose_at(980ms, p), PoseLookup::kOk) << "close to a known pose";
  EXPECT_DOUBLE_EQ(p.position.x(), 10.0);
}

TEST(PoseHistory, ReadsFlightControllerTelemetry) {
  hal::FcTelemetry t;
  t.t_sample = 5ms;
  t.position = {1, 2, 3};
  t.attitude = {0, 0, 0, 1};  // yaw pi
  Pose p;
  EXPECT_FALSE(pose_from_telemetry(t, p)) << "not valid yet";
  t.valid = true;
  ASSERT_TRUE(pose_from_telemetry(t, p));
  EXPECT_EQ(p.t, platform::Nanos(5ms));
  EXPECT_NEAR(std::abs(yaw_of(p)), M_PI, 1e-9);
}

}  // namespace
}  // namespace flyco::mapping
