// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flyco/delivery/capture_policy.hpp"

namespace flyco::delivery {
namespace {

Eigen::Isometry3d camera_at(double x, double yaw_deg = 0) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();  // turns optical z
  pose.translation() = Eigen::Vector3d(x, 0, 0);
  return pose;
}

TEST(CapturePolicy, KeepsAFramePerBaselineOrTurn) {
  CapturePolicy policy({});
  ASSERT_TRUE(policy.wants(camera_at(0), 0.2)) << "the first frame with the target in it";
  policy.kept(camera_at(0));
  EXPECT_FALSE(policy.wants(camera_at(0.5), 0.2)) << "half the 1 m baseline";
  EXPECT_FALSE(policy.wants(camera_at(0, 8), 0.2)) << "turned less than 12 degrees";
  EXPECT_TRUE(policy.wants(camera_at(1.01), 0.2));
  EXPECT_TRUE(policy.wants(camera_at(0, 13), 0.2));
  EXPECT_FALSE(policy.wants(camera_at(0.5), 0.2)) << "wants() alone does not move the reference";
  policy.kept(camera_at(1.01));
  EXPECT_FALSE(policy.wants(camera_at(1.5), 0.2));
  EXPECT_EQ(policy.kept_count(), 2);
}

TEST(CapturePolicy, TakeKeepsWhatWantsWouldAndMovesTheReference) {
  // Frames every 0.1 m along a line: one a metre, as the recorder keeps them.
  CapturePolicy policy({});
  int taken = 0;
  for (int k = 0; k <= 30; ++k) taken += policy.take(camera_at(0.1001 * k), 0.2) ? 1 : 0;
  EXPECT_EQ(taken, 4) << "at 0, 1.0, 2.0 and 3.0 m";
  EXPECT_EQ(policy.kept_count(), 4);
  EXPECT_FALSE(policy.take(camera_at(10), 0.0)) << "no target in the frame";
  EXPECT_EQ(policy.kept_count(), 4);
}

TEST(CapturePolicy, RefusesFramesWithoutTheTargetOrWithABadPose) {
  CapturePolicy policy({});
  EXPECT_FALSE(policy.wants(camera_at(0), 0.005)) << "below 1% of the image";
  EXPECT_FALSE(policy.wants(camera_at(0), std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(policy.wants(camera_at(std::numeric_limits<double>::quiet_NaN()), 0.5));
}

TEST(CapturePolicy, StopsAtTheStorageLimit) {
  CaptureConfig config;
  config.max_images = 2;
  CapturePolicy policy(config);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(policy.wants(camera_at(2.0 * i), 0.5));
    policy.kept(camera_at(2.0 * i));
  }
  EXPECT_FALSE(policy.wants(camera_at(10), 0.5));
}

TEST(CaptureConfig, ValidationNamesTheBadKey) {
  CaptureConfig c;
  EXPECT_TRUE(validate(c).is_ok());
  c.min_rotation_deg = 0;
  EXPECT_NE(validate(c).message().find("min_rotation_deg"), std::string::npos);
  c = {};
  c.min_baseline_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(validate(c).message().find("min_baseline_m"), std::string::npos);
  c = {};
  c.max_images = 0;
  EXPECT_NE(validate(c).message().find("max_images"), std::string::npos);
}

}  // namespace
}  // namespace flyco::delivery
