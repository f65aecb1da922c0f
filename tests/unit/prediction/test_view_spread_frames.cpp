// SPDX-License-Identifier: Apache-2.0
// The request's memory of frames from views spread round the target.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "flyco/prediction/view_spread_frames.hpp"

namespace flyco::prediction {
namespace {

// A frame whose camera stands at `at` (world), with the target filling its mask's centre unless
// `empty`.
perception::SegmentedFrame frame_at(std::uint64_t id, const Eigen::Vector3d& at, bool empty = false) {
  perception::SegmentedFrame f;
  f.frame = id;
  f.view.intrinsics = {64, 36, 30, 30, 32, 18};
  f.view.world_from_camera.translation() = at;
  f.image = cv::Mat3b(36, 64, cv::Vec3b(90, 120, 200));
  f.mask = cv::Mat1b::zeros(36, 64);
  if (!empty) cv::rectangle(f.mask, cv::Rect(20, 10, 24, 16), cv::Scalar(255), cv::FILLED);
  return f;
}

// Camera k of n on a circle of radius 20 m round the origin, 5 m up.
Eigen::Vector3d on_circle(int k, int n) {
  const double a = 2.0 * M_PI * k / n;
  return {20.0 * std::cos(a), 20.0 * std::sin(a), 5.0};
}

TEST(ViewSpreadFrames, ViewsFromRoundTheTargetStayWhileTheNewestCrowdOneSide) {
  ViewSpreadFrames memory;  // 8 frames
  std::uint64_t id = 1;
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(memory.offer(frame_at(id++, on_circle(k, 8))));
  // Then the drone works along one wall for a while: thirty frames 1.5 m apart near view 0.
  for (int i = 0; i < 30; ++i) memory.offer(frame_at(id++, on_circle(0, 8) + Eigen::Vector3d(0, 1.5 * (i % 3), 0.5 * i)));
  ASSERT_EQ(memory.frames().size(), 8U);
  // Every one of the eight directions still has its view (the one near view 0 may be newer).
  for (int k = 1; k < 8; ++k) {
    bool held = false;
    for (const auto& f : memory.frames()) held = held || (f.view.world_from_camera.translation() - on_circle(k, 8)).norm() < 1e-9;
    EXPECT_TRUE(held) << "direction " << k;
  }
}

TEST(ViewSpreadFrames, AViewThatWidensTheSpreadTakesTheOlderOfTheClosestTwo) {
  ViewSpreadFrames memory(ViewSpreadConfig{.capacity = 3, .same_place = 1.0});
  ASSERT_TRUE(memory.offer(frame_at(1, {0, 0, 5})));
  ASSERT_TRUE(memory.offer(frame_at(2, {3, 0, 5})));
  ASSERT_TRUE(memory.offer(frame_at(3, {20, 0, 5})));
  EXPECT_FALSE(memory.offer(frame_at(4, {22, 0, 5}))) << "2 m from a kept view, nearer than the closest two (3 m)";
  EXPECT_TRUE(memory.offer(frame_at(5, {0, 20, 5})));
  std::vector<std::uint64_t> ids;
  for (const auto& f : memory.frames()) ids.push_back(f.frame);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{2, 3, 5}));
}

TEST(ViewSpreadFrames, ANewerFrameFromTheSamePlaceReplacesTheOlderAndEmptyMasksAreNotKept) {
  ViewSpreadFrames memory;
  ASSERT_TRUE(memory.offer(frame_at(1, {0, 0, 5})));
  EXPECT_FALSE(memory.offer(frame_at(1, {0, 0, 5}))) << "the same frame again";
  EXPECT_TRUE(memory.offer(frame_at(2, {0.5, 0, 5})));
  ASSERT_EQ(memory.frames().size(), 1U);
  EXPECT_EQ(memory.frames()[0].frame, 2U);
  EXPECT_NEAR(memory.frames()[0].view.world_from_camera.translation().x(), 0.5, 1e-12);
  EXPECT_FALSE(memory.offer(frame_at(3, {10, 0, 5}, /*empty=*/true))) << "no target in the mask";
  perception::SegmentedFrame nan_pose = frame_at(4, {10, 0, 5});
  nan_pose.view.world_from_camera.translation().x() = std::nan("");
  EXPECT_FALSE(memory.offer(nan_pose));
  EXPECT_EQ(memory.frames().size(), 1U);
}

TEST(ViewSpreadFrames, ARequestGetsTheNewestFramesAndTheKeptOnesItDoesNotHold) {
  ViewSpreadFrames memory;
  std::vector<perception::SegmentedFrame> first = {frame_at(1, {0, 0, 5}), frame_at(2, {0, 20, 5})};
  memory.merge_into(first);
  EXPECT_EQ(first.size(), 2U) << "both are new: nothing else to add";
  std::vector<perception::SegmentedFrame> second = {frame_at(3, {20, 0, 5})};
  memory.merge_into(second);
  ASSERT_EQ(second.size(), 3U);
  EXPECT_EQ(second[0].frame, 3U) << "the newest stay first";
  std::vector<std::uint64_t> added = {second[1].frame, second[2].frame};
  std::sort(added.begin(), added.end());
  EXPECT_EQ(added, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(second[1].mask.size(), cv::Size(64, 36));
}

}  // namespace
}  // namespace flyco::prediction
