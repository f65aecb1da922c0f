// SPDX-License-Identifier: Apache-2.0
// The prior rises above the observed top where the frames' masks show the target from level or
// below (a water tower's tank over legs an inverted LiDAR saw), and not where a mask seen from
// above or a mask that ends at the observed top says nothing more.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "flyco/prediction/geometric_predictor.hpp"

namespace flyco::prediction {
namespace {

constexpr double kHalfX = 10, kHalfY = 6;  // m: the block is 20 x 12 m on the ground at the origin

// The block's lower `seen_height` metres of front (y = -6) and near ends, as a LiDAR under the
// body saw them flying low along the front, normalised as the request builder does.
PredictionRequest lower_part_seen(double seen_height) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Eigen::Vector3d> seen;
  for (int i = 0; i < 3000; ++i) {
    const double a = u(rng), b = u(rng) * seen_height;
    if (i % 2 == 0) seen.emplace_back(-kHalfX + a * 2 * kHalfX, -kHalfY, b);
    else seen.emplace_back(u(rng) < 0.5F ? -kHalfX : kHalfX, -kHalfY + a * kHalfY, b);
  }
  PredictionRequest r;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : seen) c += p;
  c /= double(seen.size());
  double radius = 0;
  for (const auto& p : seen) radius = std::max(radius, (p - c).norm());
  r.normalisation = {c, radius};
  for (const auto& p : seen) r.points.push_back(r.normalisation.to_local(p));
  for (const Eigen::Vector3d& o : {Eigen::Vector3d(0, -25, 2), Eigen::Vector3d(-14, -22, 2), Eigen::Vector3d(14, -22, 2)})
    r.observers.push_back(r.normalisation.to_local(o));
  r.ground_z = float(-c.z() / radius);
  return r;
}

// A 252 x 168 px camera at `eye` looking at `at` (world), and the mask of the block up to
// `height` metres in it.
SilhouetteView block_view(const PredictionRequest& r, const Eigen::Vector3d& eye, const Eigen::Vector3d& at, double height) {
  SilhouetteView v;
  v.camera.intrinsics = {252, 168, 150.0, 150.0, 126.0, 84.0};
  const Eigen::Vector3d axis = (at - eye).normalized();
  const Eigen::Vector3d right = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d rotation;
  rotation << right, axis.cross(right), axis;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = rotation;
  world_from_camera.translation() = eye;
  v.camera.local_from_camera = r.normalisation.to_local(world_from_camera);
  std::vector<cv::Point> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) != 0 ? kHalfX : -kHalfX, (i & 2) != 0 ? kHalfY : -kHalfY, (i & 4) != 0 ? height : 0);
    const Eigen::Vector3d c = rotation.transpose() * (corner - eye);
    corners.emplace_back(int(std::lround(150.0 * c.x() / c.z() + 126.0)), int(std::lround(150.0 * c.y() / c.z() + 84.0)));
  }
  std::vector<cv::Point> hull;
  cv::convexHull(corners, hull);
  v.mask = cv::Mat1b(168, 252, std::uint8_t(0));
  cv::fillConvexPoly(v.mask, hull, cv::Scalar(255));
  return v;
}

// These tests judge one request's masks; by default the rise must persist over three requests
// (rise_persistence.hpp, tested on its own and below).
GeometricPredictorConfig one_request() {
  GeometricPredictorConfig c;
  c.rise_persistence = 1;
  return c;
}

// Highest predicted point, metres above the ground.
double predicted_top(GeometricPredictor& predictor, const PredictionRequest& r) {
  PredictedSurface out;
  const auto s = predictor.predict(r, out);
  EXPECT_TRUE(s.is_ok()) << s.message();
  double top = -1e9;
  for (const auto& p : out.points) top = std::max(top, r.normalisation.to_world(p).z());
  return top;
}

// The prediction stays below `ceiling` metres and the masks raised the prior by under 0.5 m.
void expect_no_rise(const PredictionRequest& r, double ceiling) {
  GeometricPredictor predictor(one_request());
  EXPECT_LT(predicted_top(predictor, r), ceiling);
  EXPECT_LT(predictor.last_stats().masked_rise * r.normalisation.scale, 0.5);
}

TEST(MaskedTop, ThePriorRisesToTheTopAFrameFromBelowShows) {
  // Seen to 4 m by the LiDAR; cameras at 3 m in front and off the end see the whole 10 m block.
  PredictionRequest r = lower_part_seen(4.0);
  r.silhouettes = {block_view(r, {0, -30, 3}, {0, 0, 5}, 10.0), block_view(r, {-30, -3, 3}, {0, 0, 5}, 10.0)};
  GeometricPredictor predictor(one_request());
  const double top = predicted_top(predictor, r);
  EXPECT_GT(top, 9.0) << "the predicted block reaches the roof the camera saw";
  // And no higher than the two views' visual hull: from 3 m, 30 m in front, a point over the
  // footprint's back (y = 0) hides behind the 10 m front edge up to 3 + 30 * 7 / 24 = 11.75 m.
  EXPECT_LT(top, 11.9) << "no higher than the masks allow";
  EXPECT_GT(predictor.last_stats().masked_rise * r.normalisation.scale, 5.0);
  // Without the masks' rise the prediction stops where the LiDAR did.
  GeometricPredictorConfig off = one_request();
  off.rise_to_masks = false;
  GeometricPredictor flat(off);
  EXPECT_LT(predicted_top(flat, r), 5.0);
}

TEST(MaskedTop, WithPersistenceTheRiseWaitsForSuccessiveRequestsThatShowIt) {
  PredictionRequest tall = lower_part_seen(4.0);
  tall.silhouettes = {block_view(tall, {0, -30, 3}, {0, 0, 5}, 10.0), block_view(tall, {-30, -3, 3}, {0, 0, 5}, 10.0)};
  PredictionRequest flat = lower_part_seen(4.0);
  flat.silhouettes = {block_view(flat, {0, -30, 3}, {0, 0, 2}, 4.0)};
  GeometricPredictorConfig config;
  config.rise_persistence = 2;
  GeometricPredictor predictor(config);
  // One request alone shows the block 10 m tall: held back.
  flat.request_id = 1;
  EXPECT_LT(predicted_top(predictor, flat), 5.0);
  tall.request_id = 2;
  EXPECT_LT(predicted_top(predictor, tall), 5.0);
  EXPECT_GT(predictor.last_stats().masked_rise_held * tall.normalisation.scale, 5.0) << "what the masks showed, held back";
  // The next request shows it too: the prior rises to the roof.
  tall.request_id = 3;
  EXPECT_GT(predicted_top(predictor, tall), 9.0);
  EXPECT_LT(predictor.last_stats().masked_rise_held * tall.normalisation.scale, 0.5);
}

TEST(MaskedTop, AMaskThatEndsAtTheObservedTopRaisesNothing) {
  PredictionRequest r = lower_part_seen(4.0);
  r.silhouettes = {block_view(r, {0, -30, 3}, {0, 0, 2}, 4.0)};
  expect_no_rise(r, 5.0);
}

TEST(MaskedTop, AFrameLookingDownCannotVouchForSpaceAboveTheObservedTop) {
  // From 25 m up, the column over the block projects onto the block's own outline: the mask
  // there is the observed part, so it says nothing about what stands higher.
  PredictionRequest r = lower_part_seen(4.0);
  r.silhouettes = {block_view(r, {0, -12, 25}, {0, 0, 0}, 4.0)};
  expect_no_rise(r, 5.0);
}

TEST(MaskedTop, AnyFrameShowingTheSpaceEmptyStopsTheRise) {
  // The front camera's mask (leaking up into something behind, say) shows 10 m; a second one,
  // as low, off the end shows the block only 4 m tall: the visual hull is 4 m.
  PredictionRequest r = lower_part_seen(4.0);
  r.silhouettes = {block_view(r, {0, -30, 3}, {0, 0, 5}, 10.0), block_view(r, {-30, -8, 3}, {0, 0, 3}, 4.0)};
  GeometricPredictor predictor(one_request());
  EXPECT_LT(predicted_top(predictor, r), 5.0);
}

TEST(MaskedTop, AFrameUnderAWallSeenToItsTopCannotVouchForTheSpaceBehindIt) {
  // The LiDAR saw the front to its 10 m top. A camera 3 m in front of it and 2 m up sees the
  // wall over the whole column above the roof behind (a point 5 m over the back edge is at 30
  // degrees up from it, the wall's top at 70): the mask there is the wall's, in front of the
  // point, so it says nothing about it.
  PredictionRequest r = lower_part_seen(10.0);
  r.silhouettes = {block_view(r, {0, -9, 2}, {0, 0, 8}, 10.0)};
  expect_no_rise(r, 11.0);
  // From 30 m, over the wall: a point above the roof is in open sky there, and the same mask
  // shape (the block to 14 m, say a tank on it) raises the prior.
  r.silhouettes = {block_view(r, {0, -30, 3}, {0, 0, 7}, 14.0)};
  GeometricPredictor far_view(one_request());
  EXPECT_GT(predicted_top(far_view, r), 11.5);
}

}  // namespace
}  // namespace flyco::prediction
