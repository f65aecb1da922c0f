// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "flyco/perception/camera_pose_source.hpp"
#include "flyco/perception/segmented_frame_buffer.hpp"

namespace flyco::perception {
namespace {

using namespace std::chrono_literals;
constexpr double kDeg = M_PI / 180.0;

mapping::Pose body_at(platform::Nanos t, double yaw_deg) {
  mapping::Pose p;
  p.t = t;
  p.position = {1, 2, 5};
  p.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()));
  return p;
}

TEST(CameraPose, StabilisedGimbalOnTheDronesHeading) {
  // Heading 30 deg, gimbal yaw 20 deg to the left of the nose, pitched 30 deg down: the optical
  // axis is (cos 30 cos 50, cos 30 sin 50, -sin 30), right is horizontal, as the simulator has it.
  mapping::Pose body = body_at(0ms, 30);
  body.attitude = body.attitude * Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitY());  // the drone leans forward
  const Eigen::Isometry3d t = camera_in_world(body, -30 * kDeg, 20 * kDeg, 0.0, {Eigen::Vector3d(0.1, 0, -0.2)});
  const Eigen::Vector3d z = t.linear().col(2), x = t.linear().col(0), y = t.linear().col(1);
  const double c = std::cos(30 * kDeg);
  EXPECT_NEAR(z.x(), c * std::cos(50 * kDeg), 1e-9);
  EXPECT_NEAR(z.y(), c * std::sin(50 * kDeg), 1e-9);
  EXPECT_NEAR(z.z(), -0.5, 1e-9) << "stabilised: the drone's lean does not tilt the camera";
  EXPECT_NEAR(x.z(), 0.0, 1e-9) << "image rows stay level";
  EXPECT_GT(y.dot(-Eigen::Vector3d::UnitZ()), 0.8) << "image down is mostly world down";
  EXPECT_NEAR((t.translation() - body.position - body.attitude * Eigen::Vector3d(0.1, 0, -0.2)).norm(), 0.0, 1e-12);
}

TEST(CameraPose, InterpolatesBothSourcesAtTheExposureTime) {
  mapping::PoseHistory poses;
  ASSERT_TRUE(poses.push(body_at(0ms, 0)));
  ASSERT_TRUE(poses.push(body_at(100ms, 20)));
  CameraPoseSource camera(poses, {});
  ASSERT_TRUE(camera.add_gimbal({0ms, 0.0, 0.0, 0.0, true}));
  ASSERT_TRUE(camera.add_gimbal({100ms, -20 * kDeg, 0.0, 0.0, true}));
  EXPECT_FALSE(camera.add_gimbal({150ms, std::nan(""), 0.0, 0.0, true})) << "non-finite feedback refused";
  EXPECT_FALSE(camera.add_gimbal({160ms, 0.0, 0.0, 0.0, false})) << "invalid feedback refused";
  CameraView v;
  ASSERT_EQ(camera.view_at(50ms, {640, 360, 300, 300, 320, 180}, v), mapping::PoseLookup::kOk);
  const Eigen::Vector3d expected = camera_in_world(body_at(50ms, 10), -10 * kDeg, 0.0, 0.0, {}).linear().col(2);
  EXPECT_NEAR((v.axis() - expected).norm(), 0.0, 1e-9) << "heading 10 deg, pitch -10 deg at mid-time";
  EXPECT_EQ(v.intrinsics.width, 640);
  EXPECT_EQ(camera.view_at(-50ms, v.intrinsics, v), mapping::PoseLookup::kTooOld);
  EXPECT_EQ(camera.view_at(400ms, v.intrinsics, v), mapping::PoseLookup::kTooNew);
}

cv::Mat1b mask_with(std::uint8_t value) { return cv::Mat1b(36, 64, value); }

TEST(SegmentedFrameBuffer, KeepsTheNewestFramesForTheReader) {
  SegmentedFrameBuffer buffer;
  const cv::Mat3b image(36, 64, cv::Vec3b(1, 2, 3));
  for (std::uint64_t k = 0; k < 20; ++k)
    ASSERT_TRUE(buffer.publish(k, platform::Nanos(std::int64_t(k)), image, mask_with(std::uint8_t(k)), CameraView{}));
  std::vector<SegmentedFrame> frames;
  buffer.snapshot(frames);
  ASSERT_EQ(frames.size(), SegmentedFrameBuffer::kSlots);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].frame, 12 + i) << "the last eight, oldest first";
    EXPECT_EQ(frames[i].mask(0, 0), std::uint8_t(12 + i));
  }
}

TEST(SegmentedFrameBuffer, CopiesOnlyFramesAfterTheOneAReaderLastSaw) {
  SegmentedFrameBuffer buffer;
  const cv::Mat3b image(36, 64, cv::Vec3b(1, 2, 3));
  for (std::uint64_t k = 0; k < 10; ++k) ASSERT_TRUE(buffer.publish(k, platform::Nanos(0), image, mask_with(1), CameraView{}));
  std::vector<SegmentedFrame> frames;
  buffer.snapshot(frames, 7);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[0].frame, 8U);
  EXPECT_EQ(frames[1].frame, 9U);
  buffer.snapshot(frames, 9);
  EXPECT_TRUE(frames.empty());
  buffer.snapshot(frames);
  EXPECT_EQ(frames.size(), SegmentedFrameBuffer::kSlots) << "the skipped slots are ready again for the next reader";
}

TEST(SegmentedFrameBuffer, ReaderAndWriterNeverWaitAndNeverTear) {
  SegmentedFrameBuffer buffer;
  const cv::Mat3b image(36, 64, cv::Vec3b(0, 0, 0));
  std::atomic<bool> done{false};
  std::atomic<int> torn{0}, reads{0};
  std::thread reader([&] {
    std::vector<SegmentedFrame> frames;
    while (!done.load()) {
      buffer.snapshot(frames);
      for (const SegmentedFrame& f : frames) {
        // Every pixel of a frame's mask carries that frame's number: a torn copy would mix.
        double lo = 0, hi = 0;
        cv::minMaxLoc(f.mask, &lo, &hi);
        if (lo != hi || std::uint8_t(lo) != std::uint8_t(f.frame)) torn.fetch_add(1);
      }
      reads.fetch_add(1);
    }
  });
  for (std::uint64_t k = 0; k < 3000; ++k) {
    buffer.publish(k, platform::Nanos(0), image, mask_with(std::uint8_t(k)), CameraView{});
    if (k % 100 == 0) std::this_thread::sleep_for(1ms);  // let the reader overlap the writer
  }
  done = true;
  reader.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(buffer.published() + buffer.skipped(), 3000U);
  EXPECT_EQ(buffer.skipped(), 0U) << "one reader holds one slot at a time";
}

}  // namespace
}  // namespace flyco::perception
