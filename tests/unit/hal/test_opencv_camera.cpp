// SPDX-License-Identifier: Apache-2.0
// The OpenCV camera back end on an image sequence the test writes (the same VideoCapture path a
// V4L2 device or GStreamer pipeline goes through, minus the device).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "flyco/hal/opencv_camera/opencv_camera.hpp"
#include "flyco/platform/sim_clock.hpp"

namespace flyco::hal::opencv_camera {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class OpenCvCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flyco-cam-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    for (int i = 0; i < 3; ++i) {
      cv::Mat img(48, 64, CV_8UC3, cv::Scalar(10 * i, 100, 200));
      cv::imwrite((dir_ / (std::to_string(1000 + i).substr(1) + ".png")).string(), img);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OpenCvCameraTest, ReadsStampsAndCountsFrames) {
  platform::SimClock clock;
  OpenCvCameraConfig config;
  config.source = (dir_ / "%03d.png").string();
  config.intrinsics = {64, 48, 50, 50, 31.5, 23.5};
  OpenCvCamera cam(clock, config);
  ASSERT_TRUE(cam.open());
  CameraFrame f;
  for (int i = 0; i < 3; ++i) {
    clock.advance_to(platform::Nanos{100ms * (i + 1)});
    ASSERT_TRUE(cam.grab(f, 100ms)) << i;
    EXPECT_EQ(f.sequence, std::uint64_t(i));
    EXPECT_EQ(f.t_sample, platform::Nanos{100ms * (i + 1)}) << "stamped at capture";
    ASSERT_EQ(f.bgr.size(), 64U * 48U * 3U);
    EXPECT_EQ(f.bgr[0], 10 * i);  // blue channel first
    EXPECT_EQ(f.bgr[2], 200);
    EXPECT_DOUBLE_EQ(f.intrinsics.fx, 50.0);
  }
  EXPECT_FALSE(cam.grab(f, 10ms)) << "end of the sequence";
}

TEST_F(OpenCvCameraTest, MissingSourceIsAClearError) {
  platform::SimClock clock;
  OpenCvCameraConfig missing;
  missing.source = (dir_ / "none_%03d.png").string();
  OpenCvCamera cam(clock, missing);
  const platform::Status s = cam.open();
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("cannot open"), std::string::npos) << s.message();
  OpenCvCameraConfig device;
  device.source = "/dev/video97";
  OpenCvCamera dev(clock, device);
  const platform::Status d = dev.open();
  ASSERT_FALSE(d);
  EXPECT_NE(d.message().find("V4L2 device"), std::string::npos) << d.message();
}

}  // namespace
}  // namespace flyco::hal::opencv_camera
