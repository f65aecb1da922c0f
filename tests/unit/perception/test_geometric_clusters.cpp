// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "flyco/perception/geometric_clusters.hpp"

namespace flyco::perception {
namespace {

// A camera at the origin looking along +x (world ENU), 320 x 240.
CameraView looking_east() {
  CameraView v;
  v.intrinsics = {320, 240, 200, 200, 160, 120};
  Eigen::Matrix3d r;  // optical x = -world y, optical y = -world z, optical z = world x
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  v.world_from_camera.linear() = r;
  v.world_from_camera.translation() = Eigen::Vector3d(0, 0, 2);
  return v;
}

// A wall facing the camera at x = 10 covering y in [y0, y1], z in [0, 4], sampled every 5 cm,
// plus ground points.
void wall(float y0, float y1, std::vector<Eigen::Vector3f>& pts) {
  for (float y = y0; y <= y1; y += 0.05F)
    for (float z = 0.0F; z <= 4.0F; z += 0.05F) pts.emplace_back(10.0F, y, z);
}

cv::Mat1b mask_of(const CameraView& view, float y0, float y1) {
  // The wall's projection: u from y, v from z.
  cv::Mat1b m(240, 320, std::uint8_t{0});
  cv::Point2f a, b;
  float d;
  view.project({10, y1, 4}, a, d);
  view.project({10, y0, 0.01F}, b, d);
  cv::rectangle(m, cv::Point(int(a.x), int(a.y)), cv::Point(int(b.x), int(b.y)), cv::Scalar(255), cv::FILLED);
  return m;
}

TEST(GeometricClusters, SplitsATouchingNeighbourAlongTheFirstMask) {
  std::vector<Eigen::Vector3f> pts;
  wall(-2.0F, 0.0F, pts);  // target
  wall(0.05F, 2.0F, pts);  // neighbour, touching: DBSCAN joins them
  for (float x = 2; x < 20; x += 0.2F)
    for (float y = -3; y < 3; y += 0.2F) pts.emplace_back(x, y, 0.02F);  // ground
  const CameraView view = looking_east();
  GeometricClusters clusters;
  clusters.initialise(pts, view, mask_of(view, -2.0F, 0.0F));
  EXPECT_EQ(clusters.label_at({10, -1, 2}), CellLabel::kTarget);
  EXPECT_EQ(clusters.label_at({10, 1, 2}), CellLabel::kOther);
  EXPECT_EQ(clusters.label_at({5, 0, 0.02F}), CellLabel::kGround);
  // New points: the target grows upwards (joins the nearest, target cells), the neighbour too.
  std::vector<Eigen::Vector3f> more{{10.0F, -1.0F, 4.3F}, {10.0F, 1.5F, 4.3F}};
  clusters.add(more, CameraView{}, {});
  EXPECT_EQ(clusters.label_at({10, -1, 4.3F}), CellLabel::kTarget);
  EXPECT_EQ(clusters.label_at({10, 1.5F, 4.3F}), CellLabel::kOther);
  // Projection of the visible target cells covers the target's part of the image.
  std::vector<Eigen::Vector3f> centres;
  cv::Mat1b projected, covered;
  clusters.visible_targets(view, centres, projected, covered);
  EXPECT_GT(cv::countNonZero(covered), cv::countNonZero(projected)) << "the neighbour is covered too";
  EXPECT_GT(centres.size(), 100U);
  const cv::Mat1b expected(mask_of(view, -2.0F, 0.0F));
  cv::Mat1b both;
  cv::bitwise_and(projected, expected, both);
  EXPECT_GT(double(cv::countNonZero(both)) / cv::countNonZero(expected), 0.85);
  EXPECT_LT(cv::countNonZero(projected) - cv::countNonZero(both), cv::countNonZero(expected) / 5);
}

TEST(GeometricClusters, HiddenCellsAreNotRelabeled) {
  std::vector<Eigen::Vector3f> pts;
  wall(-2.0F, 2.0F, pts);
  // A pillar in front of the wall's middle, 5 m from the camera.
  for (float y = -0.3F; y <= 0.3F; y += 0.05F)
    for (float z = 0.0F; z <= 4.0F; z += 0.05F) pts.emplace_back(5.0F, y, z);
  const CameraView view = looking_east();
  GeometricClusters clusters;
  clusters.initialise(pts, view, mask_of(view, -2.0F, 2.0F));
  ASSERT_EQ(clusters.label_at({10, 1.5F, 2}), CellLabel::kTarget);
  // A corrected mask that excludes the wall behind the pillar must not relabel the hidden part.
  cv::Mat1b mask = mask_of(view, -2.0F, 2.0F);
  cv::Point2f a;
  float d;
  view.project({5, 0, 2}, a, d);
  cv::rectangle(mask, cv::Rect(int(a.x) - 12, 0, 24, 240), cv::Scalar(0), cv::FILLED);
  clusters.relabel_visible(view, mask);
  EXPECT_EQ(clusters.label_at({10, 0.0F, 2}), CellLabel::kTarget) << "behind the pillar: not seen, kept";
  EXPECT_EQ(clusters.label_at({5, 0.0F, 2}), CellLabel::kOther) << "the pillar itself";
}

TEST(GeometricClusters, AMaskLeakingIntoALookAlikeBehindDoesNotMakeItTarget) {
  // The target wall at x = 10; a same-looking wall 12 m behind it, at x = 22, right behind it
  // in the image. The first mask is the target's; a later mask leaks over the whole image.
  std::vector<Eigen::Vector3f> pts;
  wall(-2.0F, 2.0F, pts);
  const CameraView view = looking_east();
  GeometricClusters clusters;
  clusters.initialise(pts, view, mask_of(view, -2.0F, 2.0F));
  const cv::Mat1b leaked(240, 320, std::uint8_t{255});
  std::vector<Eigen::Vector3f> behind, beside;
  for (float y = -4.0F; y <= 4.0F; y += 0.1F)
    for (float z = 0.0F; z <= 6.0F; z += 0.1F) behind.emplace_back(22.0F, y, z);
  clusters.add(behind, view, leaked);
  EXPECT_NE(clusters.label_at({22, 0, 3}), CellLabel::kTarget) << "a new cell 12 m from the target";
  // The re-initialisation's corrected mask may leak as well: it relabels nothing that far.
  clusters.relabel_visible(view, leaked);
  EXPECT_NE(clusters.label_at({22, 3.5F, 5}), CellLabel::kTarget);
  // A part of the target first seen 2 m off its known cells (beyond join_cells) still comes in
  // by the mask.
  for (float y = -2.0F; y <= 2.0F; y += 0.1F) beside.emplace_back(10.0F, y, 6.0F);
  clusters.add(beside, view, leaked);
  EXPECT_EQ(clusters.label_at({10, 0, 6}), CellLabel::kTarget);
}

// The water tower's oak: its canopy came within 3-6 m of a leg, the drifting mask covered it,
// and at a 3 m reach a third of the target map was the tree. At the default 2 m (2 to 4 m)
// a canopy 3.2 m off the target's edge stays out.
TEST(GeometricClusters, ATreeAFewMetresOffTheTargetStaysOutUnderALeakingMask) {
  const auto leaked_tree = [](float reach) {
    std::vector<Eigen::Vector3f> pts, tree;
    wall(-2.0F, 0.9F, pts);  // the target's edge in the cell ending at y = 1.0
    const CameraView view = looking_east();
    ClusterConfig config;
    if (reach > 0) config.target_reach = reach;
    GeometricClusters clusters(config);
    clusters.initialise(pts, view, mask_of(view, -2.0F, 0.9F));
    for (float y = 4.1F; y <= 5.9F; y += 0.1F)
      for (float z = 1.0F; z <= 4.0F; z += 0.1F) tree.emplace_back(10.0F, y, z);
    clusters.add(tree, view, cv::Mat1b(240, 320, std::uint8_t{255}));
    return clusters.label_at({10, 5, 2.5F}) == CellLabel::kTarget;
  };
  EXPECT_FALSE(leaked_tree(0)) << "at the default reach";
  EXPECT_TRUE(leaked_tree(3.0F)) << "at the old 3 m the mask alone takes it in";
}

// A leg 0.24 m wide at 10 m is 5-6 px here: the 7 px erosion leaves none of its mask, and every
// cell fell in the uncertain band (the water tower's seed 2: the target was never found). Its
// middle line is target; the wall 4 m behind it, which the leg's mask edge touches in the
// image, stays other.
TEST(GeometricClusters, AThinLegIsTargetAndTheWallBehindItStaysOut) {
  std::vector<Eigen::Vector3f> pts;
  for (float y = -0.12F; y <= 0.121F; y += 0.04F)
    for (float z = 0.4F; z <= 4.0F; z += 0.05F) pts.emplace_back(10.0F, y, z);
  for (float y = -3.0F; y <= 3.0F; y += 0.07F)
    for (float z = 0.4F; z <= 4.0F; z += 0.07F) pts.emplace_back(14.0F, y, z);
  const CameraView view = looking_east();
  const cv::Mat1b leg = mask_of(view, -0.12F, 0.12F);
  cv::Mat1b eroded;
  cv::erode(leg, eroded, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  ASSERT_EQ(cv::countNonZero(eroded), 0) << "the case: the erosion alone leaves nothing of the leg";
  GeometricClusters clusters;
  clusters.initialise(pts, view, leg);
  EXPECT_EQ(clusters.label_at({10, 0, 2}), CellLabel::kTarget);
  EXPECT_EQ(clusters.label_at({10, 0, 3.5F}), CellLabel::kTarget);
  EXPECT_EQ(clusters.label_at({14, 0, 2}), CellLabel::kOther) << "behind the leg";
  EXPECT_EQ(clusters.label_at({14, 1.5F, 2}), CellLabel::kOther);
}

}  // namespace
}  // namespace flyco::perception
