// SPDX-License-Identifier: Apache-2.0
// The request builder: sampling to N_i, the frame that shows the most target, the masked crop
// with its intrinsics, and the Eq. 5 normalisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "flyco/prediction/request_builder.hpp"

namespace flyco::prediction {
namespace {

// A 10 m cube's surface centred at (20, 0, 5), seen by a camera at the origin looking along +x.
std::vector<Eigen::Vector3f> cube_points(std::size_t n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-5, 5);
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p(u(rng), u(rng), u(rng));
    p[int(i % 3)] = (i % 2 == 0) ? 5.0F : -5.0F;
    out.push_back(p + Eigen::Vector3f(20, 0, 5));
  }
  return out;
}

perception::CameraView camera_looking_along_x() {
  perception::CameraView v;
  v.intrinsics = {640, 360, 300, 300, 320, 180};
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x = world -y
  r.col(1) = Eigen::Vector3d(0, 0, -1);  // optical y = world -z
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // optical z = world +x
  v.world_from_camera.linear() = r;
  v.world_from_camera.translation() = Eigen::Vector3d(0, 0, 5);
  return v;
}

perception::SegmentedFrame frame_with_mask(const cv::Rect& box, std::uint64_t id) {
  perception::SegmentedFrame f;
  f.frame = id;
  f.view = camera_looking_along_x();
  f.image = cv::Mat3b(360, 640, cv::Vec3b(90, 120, 200));
  f.mask = cv::Mat1b::zeros(360, 640);
  cv::rectangle(f.mask, box, cv::Scalar(255), cv::FILLED);
  return f;
}

TEST(RequestBuilder, PicksTheFrameShowingTheMostTargetAndNormalises) {
  const auto points = cube_points(6000);
  // The cube's near face (x = 15) spans +-5 m at 15 m: +-100 px about the centre.
  std::vector<perception::SegmentedFrame> frames = {frame_with_mask({0, 0, 80, 60}, 1),
                                                    frame_with_mask({215, 75, 210, 210}, 2)};
  const std::string text = "scan the cube";
  const std::vector<Eigen::Vector3f> observers = {{0, 0, 5}, {0, 30, 5}};
  RequestInputs in{points, frames, observers, 0.0, &text, {}, 7, 1000};
  RequestBuilder builder;
  PredictionRequest req;
  RequestChoice choice;
  ASSERT_TRUE(builder.build(in, req, &choice).is_ok());
  EXPECT_EQ(choice.frame_index, 1);
  EXPECT_GT(choice.mask_fraction, 0.5);
  EXPECT_EQ(req.points.size(), 2048U);
  EXPECT_EQ(req.text, text);
  EXPECT_EQ(req.request_id, 7U);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  float radius = 0;
  for (const auto& p : req.points) {
    mean += p.cast<double>();
    radius = std::max(radius, p.norm());
  }
  EXPECT_LT((mean / 2048.0).norm(), 1e-4) << "centred on the sampled centroid";
  EXPECT_NEAR(radius, 1.0F, 1e-5) << "scaled to the unit ball";
  EXPECT_NEAR(req.normalisation.centroid.x(), 20.0, 0.3);
  EXPECT_NEAR(req.normalisation.scale, 5.0 * std::sqrt(3.0), 0.3);
  EXPECT_NEAR(req.ground_z, -5.0 / req.normalisation.scale, 0.05);
  ASSERT_EQ(req.observers.size(), 2U);
  EXPECT_TRUE(req.observers[0].isApprox(req.normalisation.to_local(Eigen::Vector3d(0, 0, 5)), 1e-5F));

  // The crop: long side 252 px, masked, and its intrinsics project the target where the
  // original camera did, moved and scaled with the crop.
  EXPECT_EQ(std::max(req.image.cols, req.image.rows), 252);
  EXPECT_EQ(req.image.size(), req.mask.size());
  const Eigen::Vector3d world(15, 1, 6);
  cv::Point2f original;
  float depth = 0;
  ASSERT_TRUE(frames[1].view.project(world.cast<float>(), original, depth));
  perception::CameraView crop_view{req.camera.intrinsics, req.normalisation.to_world(req.camera.local_from_camera)};
  cv::Point2f in_crop;
  ASSERT_TRUE(crop_view.project(world.cast<float>(), in_crop, depth));
  const double s = 252.0 / (210 + 2 * std::ceil(210 * 0.08));
  const double x0 = 215 - std::ceil(210 * 0.08), y0 = 75 - std::ceil(210 * 0.08);
  EXPECT_NEAR(in_crop.x, (original.x - x0) * s, 0.05);
  EXPECT_NEAR(in_crop.y, (original.y - y0) * s, 0.05);
  // Outside the mask the crop is black.
  EXPECT_EQ(req.image(1, 1), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(req.mask(1, 1), 0);
  EXPECT_EQ(req.mask(req.mask.rows / 2, req.mask.cols / 2), 255);
}

// Silhouettes carve a visual hull: frames from one place add nothing to each other, so after
// the image's frame the builder takes the views that stand farthest apart, not the next best
// mask shares.
TEST(RequestBuilder, SilhouettesComeFromViewsSpreadApartBeforeTheirNeighbours) {
  const auto points = cube_points(3000);
  // The best frame and ten more from within half a metre of it, each showing a bit less of the
  // cube; then two from 6 m to either side, showing the least.
  std::vector<perception::SegmentedFrame> frames = {frame_with_mask({215, 75, 210, 210}, 1)};
  for (int i = 0; i < 10; ++i) {
    perception::SegmentedFrame f = frame_with_mask({215, 75, 200 - 5 * i, 200}, std::uint64_t(2 + i));
    f.view.world_from_camera.translation().y() += 0.05 * (i + 1);
    frames.push_back(f);
  }
  for (const double side : {-6.0, 6.0}) {
    // The cube's centre shows 90 px off the image centre, to the right from the left side.
    perception::SegmentedFrame f = frame_with_mask({side > 0 ? 360 : 180, 130, 100, 100}, frames.size() + 1);
    f.view.world_from_camera.translation().y() = side;
    frames.push_back(f);
  }
  RequestInputs in{points, frames, {}, 0.0, nullptr, {}, 1, 0};
  RequestBuilderConfig config;
  config.silhouettes = 3;
  RequestBuilder builder(config);
  PredictionRequest req;
  RequestChoice choice;
  ASSERT_TRUE(builder.build(in, req, &choice).is_ok());
  ASSERT_EQ(choice.frame_index, 0);
  ASSERT_EQ(req.silhouettes.size(), 3U);
  std::vector<double> sides;
  for (const auto& s : req.silhouettes) sides.push_back(req.normalisation.to_world(s.camera.local_from_camera).translation().y());
  std::sort(sides.begin(), sides.end());
  EXPECT_NEAR(sides.front(), -6.0, 1e-6) << "the view from one side";
  EXPECT_NEAR(sides.back(), 6.0, 1e-6) << "and from the other";
  EXPECT_NEAR(sides[1], 0.5, 1e-6) << "then the neighbour farthest from the image's view";
}

// The map's free space rides with the request as a grid round the target: a cell is free only
// where the map saw its centre and its inner points empty, so a cell the cube's top cuts is not.
TEST(RequestBuilder, TheFreeSpaceGridMarksOnlyCellsTheMapSawEmpty) {
  const auto points = cube_points(3000);
  std::vector<perception::SegmentedFrame> frames = {frame_with_mask({215, 75, 210, 210}, 1)};
  const double roof = 10.0;  // the cube's top: the map saw everything above it empty
  RequestInputs in{points, frames, {}, 0.0, nullptr, [roof](const Eigen::Vector3d& p) { return p.z() > roof; }, 1, 0};
  RequestBuilder builder;
  PredictionRequest req;
  ASSERT_TRUE(builder.build(in, req).is_ok());
  const FreeSpaceGrid& f = req.free_space;
  ASSERT_FALSE(f.empty());
  ASSERT_EQ(f.free.size(), std::size_t(f.nx) * f.ny * f.nz);
  EXPECT_LE(std::max({f.nx, f.ny, f.nz}), RequestLimits::kMaxFreeCells);
  // It reaches past the cube (10 m, +-5 m about (20, 0, 5)) on every side.
  const Eigen::Vector3d lo = req.normalisation.to_world(f.origin);
  const Eigen::Vector3d hi = req.normalisation.to_world(Eigen::Vector3f(f.origin + f.cell * Eigen::Vector3f(float(f.nx), float(f.ny), float(f.nz))));
  EXPECT_LT(lo.x(), 15.0);
  EXPECT_GT(hi.x(), 25.0);
  EXPECT_GT(hi.z(), roof);
  const double cell_m = f.cell * req.normalisation.scale;
  std::size_t free = 0, straddling_free = 0;
  for (int k = 0; k < f.nz; ++k) {
    const double bottom = lo.z() + k * cell_m, centre = bottom + 0.5 * cell_m;
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const bool marked = f.free[(std::size_t(k) * f.ny + j) * f.nx + i] != 0;
        free += marked ? 1 : 0;
        if (bottom > roof + 1e-4) EXPECT_TRUE(marked) << "cell " << i << "," << j << "," << k << " lies wholly above the top";
        if (centre - 0.25 * cell_m <= roof - 1e-4 && marked) ++straddling_free;  // float rounding: well under a millimetre
      }
  }
  EXPECT_GT(free, 0U);
  EXPECT_EQ(straddling_free, 0U) << "a cell whose inner points reach below the top is not free";
  // Without the map's answer, no grid.
  in.is_free = nullptr;
  PredictionRequest bare;
  ASSERT_TRUE(builder.build(in, bare).is_ok());
  EXPECT_TRUE(bare.free_space.empty());
}

TEST(RequestBuilder, WithoutAFrameOnTheTargetTheRequestGoesWithoutAnImage) {
  const auto points = cube_points(3000);
  std::vector<perception::SegmentedFrame> frames = {frame_with_mask({0, 0, 40, 40}, 1)};
  RequestInputs in{points, frames, {}, std::nan(""), nullptr, {}, 1, 0};
  RequestBuilder builder;
  PredictionRequest req;
  RequestChoice choice;
  ASSERT_TRUE(builder.build(in, req, &choice).is_ok());
  EXPECT_EQ(choice.frame_index, -1);
  EXPECT_TRUE(req.image.empty());
  EXPECT_TRUE(std::isnan(req.ground_z));
}

TEST(RequestBuilder, AFewTargetPointsFarFromTheBodyAreNotSampled) {
  // A tree 20 m off that the segmentation once took for the target: farthest-point sampling
  // alone would pick all of its points, being the farthest from everything.
  auto points = cube_points(6000);
  for (int i = 0; i < 12; ++i) points.push_back(Eigen::Vector3f(45.0F + 0.3F * float(i % 4), 20.0F, 3.0F + 0.3F * float(i / 4)));
  RequestInputs in{points, {}, {}, 0.0, nullptr, {}, 1, 0};
  RequestBuilder builder;
  PredictionRequest req;
  RequestChoice choice;
  ASSERT_TRUE(builder.build(in, req, &choice).is_ok());
  EXPECT_EQ(choice.stray_points, 12U);
  for (const auto& p : req.points) {
    const Eigen::Vector3d w = req.normalisation.to_world(p);
    EXPECT_LT(w.x(), 25.5) << "a stray point was sampled: " << w.transpose();
    EXPECT_LT(w.y(), 5.5) << "a stray point was sampled: " << w.transpose();
  }
  EXPECT_NEAR(req.normalisation.centroid.x(), 20.0, 0.3) << "the centroid is the body's";
}

TEST(RequestBuilder, RefusesTooFewOrNonFinitePoints) {
  RequestBuilder builder;
  PredictionRequest req;
  req.text = "untouched";
  std::vector<Eigen::Vector3f> few(10, Eigen::Vector3f::Ones());
  EXPECT_NE(builder.build({few, {}, {}, 0, nullptr, {}, 1, 0}, req).message().find("fewer than"), std::string::npos);
  auto points = cube_points(100);
  points[50].x() = std::nanf("");
  EXPECT_NE(builder.build({points, {}, {}, 0, nullptr, {}, 1, 0}, req).message().find("not finite"), std::string::npos);
  EXPECT_EQ(req.text, "untouched");
}

}  // namespace
}  // namespace flyco::prediction
