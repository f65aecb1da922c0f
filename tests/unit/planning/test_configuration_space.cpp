// SPDX-License-Identifier: Apache-2.0
// The mesh queries under the global planner: the BVH, the four inside tests (paper, Eqs. 8-9)
// against the winding number, and the camera's visibility rule.
#include <gtest/gtest.h>

#include <random>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/inside_tests.hpp"
#include "flyco/planning/triangle_bvh.hpp"
#include "voxel_solids.hpp"

namespace flyco::planning {
namespace {

// A square ring: 8 x 8 m outside, a 4 x 4 m hole through it, 3 m tall. Its vertex centroid is
// in the hole, outside the solid: the case that breaks ray casting to the centroid.
SurfaceMesh ring() {
  return test::voxel_solid(8, 8, 3, 1.0F, Eigen::Vector3f(-4, -4, 0),
                           [](int i, int j, int) { return i < 2 || i >= 6 || j < 2 || j >= 6; });
}

Eigen::Vector3f centroid(const SurfaceMesh& m) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& v : m.vertices) c += v;
  return c / float(m.vertices.size());
}

TEST(TriangleBvh, CrossingsClosestPointAndBlockingOnABox) {
  const SurfaceMesh box = test::box_block(4, 4, 4);
  ASSERT_TRUE(check_mesh(box).is_ok());
  TriangleBvh bvh;
  bvh.build(box);
  EXPECT_EQ(bvh.triangle_count(), box.triangles.size());
  // Through the box (two walls), into it (one), beside it (none).
  EXPECT_EQ(bvh.count_crossings({-5, 0.3F, 1.7F}, {5, 0.3F, 1.7F}), 2U);
  EXPECT_EQ(bvh.count_crossings({-5, 0.3F, 1.7F}, {0, 0.3F, 1.7F}), 1U);
  EXPECT_EQ(bvh.count_crossings({-5, 3, 1.7F}, {5, 3, 1.7F}), 0U);
  EXPECT_TRUE(bvh.segment_blocked({-5, 0.3F, 1.7F}, {5, 0.3F, 1.7F}));
  // Ending on the wall: the margin keeps the wall from hiding its own point.
  EXPECT_FALSE(bvh.segment_blocked({-5, 0.3F, 1.7F}, {-2, 0.3F, 1.7F}, 0.05F));
  EXPECT_NEAR(bvh.first_crossing({-5, 0.3F, 1.7F}, {5, 0.3F, 1.7F}), 0.3F, 1e-5F);
  const ClosestPoint c = bvh.closest({3.5F, 0.2F, 2.1F}, 10);
  EXPECT_NEAR(c.distance, 1.5F, 1e-5F);
  EXPECT_NEAR(c.point.x(), 2.0F, 1e-5F);
  EXPECT_FALSE(std::isfinite(bvh.closest({30, 0, 0}, 5).distance));
  EXPECT_TRUE(bvh.any_within({3.5F, 0.2F, 2.1F}, 1.6F));
  EXPECT_FALSE(bvh.any_within({3.5F, 0.2F, 2.1F}, 1.4F));
}

TEST(InsideTests, AllAgreeWithTheWindingNumberOnAConvexBox) {
  const SurfaceMesh box = test::box_block(6, 4, 5);
  TriangleBvh bvh;
  bvh.build(box);
  InlierSet inliers;
  ASSERT_TRUE(inliers.build(box, vertex_normals(box), bvh).is_ok());
  SignedDistance sdf;
  sdf.build(box, bvh);
  const Eigen::Vector3f c = centroid(box);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(-6, 6), y(-5, 5), z(-1, 7);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3f p(x(rng), y(rng), z(rng));
    const bool truth = winding_number(box, p) > 0.5;
    EXPECT_EQ(inliers.inside(p, bvh), truth) << p.transpose();
    EXPECT_EQ(sdf.inside(p), truth) << p.transpose();
    EXPECT_EQ(inside_by_centroid_ray(p, c, bvh), truth) << p.transpose();
  }
  EXPECT_NEAR(sdf.distance({0, 0, 2.5F}), -2.0F, 1e-4F);
  EXPECT_NEAR(sdf.distance({5, 0, 2.5F}), 2.0F, 1e-4F);
}

TEST(InsideTests, InliersStayRightWhereRayCastingToTheCentroidFails) {
  const SurfaceMesh m = ring();
  ASSERT_TRUE(check_mesh(m).is_ok());
  TriangleBvh bvh;
  bvh.build(m);
  InlierSet inliers;
  ASSERT_TRUE(inliers.build(m, vertex_normals(m), bvh).is_ok());
  for (const auto& p : inliers.points()) EXPECT_GT(winding_number(m, p), 0.5) << "inlier outside: " << p.transpose();
  const Eigen::Vector3f c = centroid(m);
  ASSERT_LT(winding_number(m, c), 0.5) << "the ring's centroid should be in its hole";
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> xy(-6, 6), z(-1, 4);
  int inlier_wrong = 0, centroid_wrong = 0, n = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3f p(xy(rng), xy(rng), z(rng));
    const bool truth = winding_number(m, p) > 0.5;
    inlier_wrong += inliers.inside(p, bvh) != truth ? 1 : 0;
    centroid_wrong += inside_by_centroid_ray(p, c, bvh) != truth ? 1 : 0;
    ++n;
  }
  EXPECT_EQ(inlier_wrong, 0);
  // With the centroid outside, every answer is flipped for points whose segment to it crosses
  // the ring once: a large share.
  EXPECT_GT(centroid_wrong, n / 10);
}

TEST(InsideTests, AMeshTurnedInsideOutIsRefused) {
  // Normal lines have no sign, so Eq. 9 would find the same inliers; the outward orientation
  // the visibility rule needs is checked on the mesh instead (its enclosed volume).
  SurfaceMesh inverted = test::box_block(4, 4, 4);
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  const auto status = check_mesh(inverted);
  EXPECT_FALSE(status.is_ok());
  EXPECT_NE(status.message().find("inside out"), std::string::npos) << status.message();
}

TEST(CameraModel, FrustumRangeIncidenceAndOcclusion) {
  CameraModel cam;
  const Viewpoint vp = aim({-6, 0, 2}, {1, 0, 0}, cam);
  EXPECT_NEAR(vp.pitch, 0.0F, 1e-6F);
  EXPECT_NEAR(vp.yaw, 0.0F, 1e-6F);
  const ViewFrustum f(vp, cam);
  const Eigen::Vector3f facing(-1, 0, 0);
  EXPECT_TRUE(f.admits({-2, 0, 2}, facing));
  EXPECT_FALSE(f.admits({-2, 0, 2}, -facing));                 // its back
  EXPECT_FALSE(f.admits({-2, 3.5F, 2}, facing));               // beyond the 37.5 degree half-width
  EXPECT_FALSE(f.admits({-2, 0, 5}, facing));                  // above the 27.5 degree half-height
  EXPECT_FALSE(f.admits({3, 0, 2}, facing));                   // beyond 8 m
  EXPECT_FALSE(f.admits({-2, 0, 2}, Eigen::Vector3f(-0.2F, 0.98F, 0).normalized()));  // 78 degrees off
  const SurfaceMesh box = test::box_block(2, 2, 4);  // x in [-1, 1]
  TriangleBvh bvh;
  bvh.build(box);
  EXPECT_TRUE(f.sees({-1, 0.3F, 2}, facing, bvh));
  EXPECT_FALSE(f.sees({1.5F, 0.3F, 2}, facing, bvh));  // behind the box
  // Pitch stays within the gimbal: straight up is clamped.
  EXPECT_NEAR(aim({0, 0, 0}, {0, 0, 1}, cam).pitch, cam.pitch_max, 1e-6F);
}

}  // namespace
}  // namespace flyco::planning
