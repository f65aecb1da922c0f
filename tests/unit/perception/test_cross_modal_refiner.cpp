// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <limits>
#include <opencv2/imgproc.hpp>

#include "flyco/perception/cross_modal_refiner.hpp"
#include "flyco/perception/sim_segmenter.hpp"

namespace flyco::perception {
namespace {

// A camera at (0, 0, 2) looking east at a 4 x 4 m wall 10 m away (object id 5), 160 x 120.
struct Bench {
  CameraView view;
  cv::Mat_<std::uint16_t> ids = cv::Mat_<std::uint16_t>(120, 160, std::uint16_t{0});
  cv::Mat3b image = cv::Mat3b(120, 160, cv::Vec3b(100, 100, 100));
  std::vector<Eigen::Vector3f> points;
  Bench() {
    view.intrinsics = {160, 120, 100, 100, 80, 60};
    Eigen::Matrix3d r;
    r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    view.world_from_camera.linear() = r;
    view.world_from_camera.translation() = Eigen::Vector3d(0, 0, 2);
    for (float y = -2; y <= 2; y += 0.05F)
      for (float z = 0.5F; z <= 4.5F; z += 0.05F) points.emplace_back(10.0F, y, z);
    cv::Point2f a, b;
    float d;
    view.project({10, 2, 4.5F}, a, d);
    view.project({10, -2, 0.5F}, b, d);
    cv::rectangle(ids, cv::Point(int(a.x), int(a.y)), cv::Point(int(b.x), int(b.y)), cv::Scalar(5), cv::FILLED);
  }
  PerceptionFrame frame(std::uint64_t k) const { return {k, platform::Nanos(std::int64_t(k) * 100'000'000), image, view, points}; }
};

SimSegmenterConfig clean_model() {
  SimSegmenterConfig c;
  c.boundary_noise = c.leakage = c.drift = c.collapse = false;
  return c;
}

TEST(CrossModalRefiner, LabelsTheTargetAndKeepsRunningThroughBadInput) {
  Bench b;
  SimSegmenter model(clean_model());
  model.set_object_ids(b.ids);
  CrossModalRefiner refiner(model);
  const Prompt prompt{"the wall", {cv::Rect2f(40, 20, 80, 80)}, {}};
  ASSERT_TRUE(refiner.start(b.frame(0), prompt).is_ok());
  PerceptionResult out;
  ASSERT_TRUE(refiner.process(b.frame(1), out).is_ok());
  std::size_t target = 0;
  for (const auto& p : out.labeled) target += p.label == mapping::PointLabel::kTarget;
  EXPECT_GT(double(target) / double(out.labeled.size()), 0.9);
  EXPECT_GT(out.box_iou, 0.9);

  // NaN points are dropped and counted.
  PerceptionFrame with_nan = b.frame(2);
  std::vector<Eigen::Vector3f> pts = b.points;
  pts.push_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  with_nan.points = pts;
  ASSERT_TRUE(refiner.process(with_nan, out).is_ok());
  EXPECT_EQ(refiner.counters().rejected_points, 1U);
  EXPECT_EQ(out.labeled.size(), b.points.size());

  // An image of the wrong size and a non-finite pose are refused with the reason.
  PerceptionFrame small = b.frame(3);
  small.image = cv::Mat3b(60, 80, cv::Vec3b(0, 0, 0));
  platform::Status s = refiner.process(small, out);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("80x60"), std::string::npos) << s.message();
  PerceptionFrame lost = b.frame(4);
  lost.view.world_from_camera.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(refiner.process(lost, out).is_ok());
  EXPECT_EQ(refiner.counters().rejected_frames, 2U);

  // ... and the next good frame goes through as before.
  ASSERT_TRUE(refiner.process(b.frame(5), out).is_ok());
  EXPECT_GT(out.box_iou, 0.9);
}

TEST(CrossModalRefiner, AnEmptyMaskDoesNotEraseTheTarget) {
  Bench b;
  SimSegmenter model(clean_model());
  model.set_object_ids(b.ids);
  CrossModalRefiner refiner(model);
  ASSERT_TRUE(refiner.start(b.frame(0), {"the wall", {cv::Rect2f(40, 20, 80, 80)}, {}}).is_ok());
  // The model loses the target (an id image without it: as if the wall changed looks) ...
  model.set_object_ids(cv::Mat_<std::uint16_t>(120, 160, std::uint16_t{0}));
  PerceptionResult out;
  ASSERT_TRUE(refiner.process(b.frame(1), out).is_ok());
  EXPECT_EQ(cv::countNonZero(out.mask), 0) << "nothing to find, even with virtual prompts";
  EXPECT_TRUE(out.reinitialised);
  EXPECT_EQ(refiner.counters().empty_masks, 1U);
  // ... and back: the empty mask did not relabel the 3D target.
  model.set_object_ids(b.ids);
  ASSERT_TRUE(refiner.process(b.frame(2), out).is_ok());
  std::size_t target = 0;
  for (const auto& p : out.labeled) target += p.label == mapping::PointLabel::kTarget;
  EXPECT_GT(double(target) / double(out.labeled.size()), 0.9);
}

TEST(CrossModalRefiner, StartRefusesAPromptThatSelectsNothing) {
  Bench b;
  SimSegmenter model(clean_model());
  model.set_object_ids(b.ids);
  CrossModalRefiner refiner(model);
  EXPECT_FALSE(refiner.start(b.frame(0), {"text alone", {}, {}}).is_ok()) << "needs a box or a click";
  const platform::Status s = refiner.start(b.frame(0), {"the sky", {cv::Rect2f(0, 0, 10, 5)}, {}});
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("selects nothing"), std::string::npos) << s.message();
  PerceptionResult out;
  EXPECT_FALSE(refiner.process(b.frame(1), out).is_ok()) << "not started";
}

}  // namespace
}  // namespace flyco::perception
