// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "flyco/perception/box_tracker.hpp"
#include "flyco/geometry/farthest_point_sampling.hpp"
#include "farthest_point_reference.hpp"
#include "flyco/perception/memory_bank.hpp"

namespace flyco::perception {
namespace {

Segmentation square_at(int x, int y, int size = 20) {
  Segmentation s;
  s.mask = cv::Mat1b(120, 160, std::uint8_t{0});
  cv::rectangle(s.mask, cv::Rect(x, y, size, size), cv::Scalar(255), cv::FILLED);
  s.score = 0.9F;
  s.features = cv::Mat::zeros(1, 64, CV_32F);
  return s;
}

TEST(MemoryBank, KeepsTheLastWindowAndStaysBounded) {
  MemoryBank bank(30);
  CameraView view;
  std::size_t bytes_at_full = 0;
  for (std::uint64_t f = 0; f < 5000; ++f) {
    bank.push(f, square_at(int(f % 100), 10), view, 0.5F, 0.5F);
    if (f == 29) bytes_at_full = bank.bytes();
  }
  EXPECT_EQ(bank.size(), 30U);
  EXPECT_EQ(bank.newest().frame, 4999U);
  EXPECT_EQ(bank.bytes(), bytes_at_full) << "memory is flat once the window filled";
}

TEST(MemoryBank, SelectsMostRecentOrBestScored) {
  MemoryBank bank(10);
  CameraView view;
  for (std::uint64_t f = 0; f < 10; ++f) {
    // Frames 2 and 5 are the consistent ones.
    const float s = (f == 2 || f == 5) ? 0.9F : 0.1F;
    bank.push(f, square_at(10, 10), view, s, s);
  }
  auto recent = bank.select(3, KeyframePolicy::kMostRecent);
  ASSERT_EQ(recent.size(), 3U);
  EXPECT_EQ(recent[0]->frame, 9U);
  EXPECT_EQ(recent[2]->frame, 7U);
  auto best = bank.select(3, KeyframePolicy::kScored);
  ASSERT_EQ(best.size(), 3U);
  EXPECT_EQ(best[0]->frame, 5U) << "best first, newer first among equals";
  EXPECT_EQ(best[1]->frame, 2U);
  EXPECT_EQ(best[2]->frame, 9U);
}

TEST(BoxTracker, PredictsConstantVelocityMotion) {
  BoxTracker t;
  t.reset({100, 50, 40, 30});
  for (int k = 1; k <= 20; ++k) {
    t.predict();
    t.update({100.0 + 5 * k, 50, 40, 30});
  }
  const cv::Rect2d next = t.predict();
  EXPECT_NEAR(next.x, 205, 2.0) << "five pixels a frame to the right";
  EXPECT_NEAR(next.width, 40, 1.0);
  EXPECT_GT(box_iou(next, {205, 50, 40, 30}), 0.9);
}

TEST(MaskOps, BoxAndPixelIou) {
  const Segmentation a = square_at(10, 10), b = square_at(20, 10);
  EXPECT_EQ(mask_box(a.mask), cv::Rect(10, 10, 20, 20));
  EXPECT_NEAR(pixel_iou(a.mask, b.mask), 200.0 / 600.0, 1e-9);
  EXPECT_NEAR(box_iou(cv::Rect(10, 10, 20, 20), cv::Rect(20, 10, 20, 20)), 200.0 / 600.0, 1e-9);
  const cv::Mat1b empty(10, 10, std::uint8_t{0});
  EXPECT_EQ(mask_box(empty), cv::Rect());
  EXPECT_EQ(pixel_iou(empty, empty), 0.0);
}

TEST(FarthestPointSampling, SpreadsOverTheSet) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 100; ++i) pts.emplace_back(float(i), 0, 0);
  std::vector<std::size_t> chosen;
  std::vector<float> scratch;
  geometry::farthest_point_sample(pts, 3, chosen, scratch);
  ASSERT_EQ(chosen.size(), 3U);
  EXPECT_EQ(chosen[0], 50U) << "starts at the centroid";
  EXPECT_TRUE((chosen[1] == 0 && chosen[2] == 100) || (chosen[1] == 100 && chosen[2] == 0)) << "then the ends";
  geometry::farthest_point_sample(pts, 500, chosen, scratch);
  EXPECT_EQ(chosen.size(), pts.size()) << "never more than the set";
}

TEST(FarthestPointSampling, ChoosesExactlyWhatThePointByPointScanChose) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-20, 20);
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 3001; ++i) cloud.emplace_back(u(rng), u(rng), 0.1F * std::round(u(rng)));  // an odd count: a SIMD tail
  for (int i = 0; i < 40; ++i) cloud.push_back(cloud[std::size_t(7 * i)]);                     // duplicates: ties
  std::vector<std::size_t> chosen;
  std::vector<float> scratch;
  geometry::farthest_point_sample(cloud, 512, chosen, scratch);
  EXPECT_EQ(chosen, test::farthest_point_reference(cloud, 512));
  const std::vector<Eigen::Vector3f> same(9, Eigen::Vector3f(1, 2, 3));
  geometry::farthest_point_sample(same, 4, chosen, scratch);
  EXPECT_EQ(chosen, test::farthest_point_reference(same, 4)) << "all one point: stops after the first";
  EXPECT_EQ(chosen.size(), 1U);
}

}  // namespace
}  // namespace flyco::perception
