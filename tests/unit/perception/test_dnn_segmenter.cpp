// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "flyco/perception/dnn_segmenter.hpp"
#include "tiny_onnx.hpp"

namespace flyco::perception {
namespace {

class DnnSegmenterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("flyco_dnn_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    model_ = (dir_ / "tiny_red.onnx").string();
    ASSERT_TRUE(test::write_red_segmenter(model_, 32));
    config_.model_path = model_;
    config_.input_width = config_.input_height = 32;
    config_.mean = {0, 0, 0};
    config_.std = {255, 255, 255};  // the tiny model expects 0..1
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A grey 128 x 96 image with a red square on the left and a red disc on the right.
  static cv::Mat3b scene() {
    cv::Mat3b img(96, 128, cv::Vec3b(120, 120, 120));
    cv::rectangle(img, cv::Rect(10, 30, 32, 32), cv::Scalar(30, 30, 220), cv::FILLED);
    cv::circle(img, cv::Point(95, 48), 18, cv::Scalar(30, 30, 220), cv::FILLED);
    return img;
  }

  std::filesystem::path dir_;
  std::string model_;
  DnnSegmenterConfig config_;
};

TEST_F(DnnSegmenterTest, RunsTheModelFileAndSelectsWhatThePromptPointsAt) {
  std::unique_ptr<DnnSegmenter> seg;
  ASSERT_TRUE(DnnSegmenter::load(config_, seg).is_ok());
  const cv::Mat3b img = scene();
  Prompt click{"the red box", {}, {{cv::Point2f(26, 46), true}}};
  SegmentRequest request;
  request.image = img;
  request.prompt = &click;
  Segmentation out;
  ASSERT_TRUE(seg->segment(request, out).is_ok());
  ASSERT_EQ(out.mask.size(), img.size()) << "logits are resized back to the image";
  const cv::Rect box = mask_box(out.mask);
  EXPECT_NEAR(box.x, 10, 3);
  EXPECT_NEAR(box.width, 32, 5);
  EXPECT_LT(box.x + box.width, 60) << "the disc was not clicked";
  EXPECT_GT(out.score, 0.5F);
  // A box around the disc selects the disc.
  Prompt boxed{"the red disc", {cv::Rect2f(70, 25, 50, 48)}, {}};
  request.prompt = &boxed;
  ASSERT_TRUE(seg->segment(request, out).is_ok());
  EXPECT_GT(mask_box(out.mask).x, 70);
  // Without a visual prompt it follows the best keyframe.
  MemoryEntry previous;
  previous.mask = cv::Mat1b(img.size(), std::uint8_t{0});
  cv::rectangle(previous.mask, cv::Rect(10, 30, 32, 32), cv::Scalar(255), cv::FILLED);
  previous.box = mask_box(previous.mask);
  const MemoryEntry* keyframes[] = {&previous};
  Prompt text{"the red box", {}, {}};
  request.prompt = &text;
  request.keyframes = keyframes;
  ASSERT_TRUE(seg->segment(request, out).is_ok());
  EXPECT_GT(pixel_iou(out.mask, previous.mask), 0.8);
  // Nothing to follow: an empty mask, not an error.
  request.keyframes = {};
  ASSERT_TRUE(seg->segment(request, out).is_ok());
  EXPECT_EQ(cv::countNonZero(out.mask), 0);
}

TEST_F(DnnSegmenterTest, BadModelsAndConfigurationsAreRefusedWithTheReason) {
  std::unique_ptr<DnnSegmenter> seg;
  DnnSegmenterConfig missing = config_;
  missing.model_path = (dir_ / "absent.onnx").string();
  platform::Status s = DnnSegmenter::load(missing, seg);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("absent.onnx"), std::string::npos) << s.message();

  const std::string garbage = (dir_ / "garbage.onnx").string();
  std::ofstream(garbage) << "not a protocol buffer";
  DnnSegmenterConfig bad = config_;
  bad.model_path = garbage;
  s = DnnSegmenter::load(bad, seg);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("garbage.onnx"), std::string::npos) << s.message();

  DnnSegmenterConfig zero_std = config_;
  zero_std.std = {1, 0, 1};
  EXPECT_FALSE(DnnSegmenter::load(zero_std, seg).is_ok());

  // A tensor name the model does not have fails the frame, not the process.
  DnnSegmenterConfig wrong_name = config_;
  wrong_name.mask_output = "no_such_tensor";
  ASSERT_TRUE(DnnSegmenter::load(wrong_name, seg).is_ok());
  const cv::Mat3b img = scene();
  Prompt click{"", {}, {{cv::Point2f(26, 46), true}}};
  SegmentRequest request;
  request.image = img;
  request.prompt = &click;
  Segmentation out;
  s = seg->segment(request, out);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("inference failed"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace flyco::perception
