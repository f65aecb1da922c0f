// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "flyco/delivery/image_recorder.hpp"

namespace flyco::delivery {
namespace {

namespace fs = std::filesystem;

perception::CameraView view_at(double x) {
  perception::CameraView v;
  v.intrinsics.width = 64;
  v.intrinsics.height = 36;
  v.intrinsics.fx = v.intrinsics.fy = 40;
  v.intrinsics.cx = 31.5;
  v.intrinsics.cy = 17.5;
  v.world_from_camera.translation() = Eigen::Vector3d(x, 0, 5);
  return v;
}

class ImageRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fs::temp_directory_path() / ("recorder-test-" + std::to_string(::getpid())); }
  void TearDown() override { fs::remove_all(dir_); }
  // Frame k: the camera 0.4 m further along x each time, the target in the whole mask.
  void publish(std::uint64_t k, std::uint8_t mask = 255) {
    const cv::Mat3b image(36, 64, cv::Vec3b(std::uint8_t(10 * k), 100, 200));
    ASSERT_TRUE(buffer_.publish(k, platform::Nanos(std::int64_t(k) * 100'000'000), image, cv::Mat1b(36, 64, mask), view_at(0.4 * double(k))));
  }
  fs::path dir_;
  perception::SegmentedFrameBuffer buffer_;
};

TEST_F(ImageRecorderTest, KeepsKeyframesAsJpegsWithAReadableModel) {
  ImageRecorder recorder({}, dir_);
  ASSERT_TRUE(recorder.open().is_ok());
  for (std::uint64_t k = 0; k < 12; ++k) {
    publish(k);
    if (k % 3 == 2) recorder.step(buffer_);  // the storage thread looks at every third frame
  }
  recorder.step(buffer_);
  // 0.4 m per frame, 1 m baseline: frames 0, 3, 6, 9 (1.2 m apart).
  ASSERT_EQ(recorder.images().size(), 4U);
  EXPECT_EQ(recorder.stats().frames_seen, 12U) << "each frame looked at once";
  EXPECT_EQ(recorder.images()[1].t, platform::Nanos(300'000'000));
  recorder.close();
  ColmapModel model;
  ASSERT_TRUE(read_colmap_model(dir_, model).is_ok());
  ASSERT_EQ(model.images.size(), 4U);
  EXPECT_EQ(model.camera.fx, 40);
  for (const ColmapImage& image : model.images) {
    const cv::Mat decoded = cv::imread((dir_ / "images" / image.name).string());
    ASSERT_FALSE(decoded.empty()) << image.name;
    EXPECT_EQ(decoded.cols, 64);
  }
  EXPECT_NEAR(model.images[3].world_from_camera.translation().x(), 3.6, 1e-6);
  EXPECT_TRUE(fs::exists(dir_ / "points3D.txt"));
}

TEST_F(ImageRecorderTest, SkipsFramesWithoutTheTarget) {
  ImageRecorder recorder({}, dir_);
  ASSERT_TRUE(recorder.open().is_ok());
  for (std::uint64_t k = 0; k < 6; ++k) publish(3 * k, 0);
  recorder.step(buffer_);
  EXPECT_TRUE(recorder.images().empty());
  EXPECT_FALSE(fs::exists(dir_ / "cameras.txt")) << "no camera line before the first image";
}

TEST_F(ImageRecorderTest, AnUnwritableFolderIsAnErrorThatNamesIt) {
  const fs::path blocker = dir_.string() + "-file";
  { std::FILE* f = std::fopen(blocker.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }
  ImageRecorder recorder({}, blocker / "delivery");
  const platform::Status s = recorder.open();
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find(blocker.string()), std::string::npos) << s.message();
  recorder.step(buffer_);  // harmless after a failed open
  fs::remove(blocker);
}

}  // namespace
}  // namespace flyco::delivery
