// SPDX-License-Identifier: Apache-2.0
// The two-stage baseline's pieces: the lawnmower covers its area lane by lane from the corner
// nearest the drone, route progress trims what was flown or given up, and the height-field
// model of a building's walls alone (its roof never seen) comes out as one closed solid.
#include <gtest/gtest.h>

#include <cmath>

#include "height_field_model.hpp"
#include "survey_route.hpp"

namespace flyco::sim_app {
namespace {

TEST(Lawnmower, LanesCoverTheAreaBackAndForthFromTheNearestCorner) {
  const Eigen::AlignedBox2f area(Eigen::Vector2f(0, 0), Eigen::Vector2f(20, 20));
  LawnmowerConfig c;
  c.lane_spacing = 10;
  c.point_step = 5;
  const auto route = lawnmower(area, {25, -3}, c);  // nearest corner: (20, 0)
  ASSERT_EQ(route.size(), 15U);                      // 3 lanes of 5 points
  EXPECT_FLOAT_EQ(route.front().x, 20);
  EXPECT_FLOAT_EQ(route.front().y, 0);
  EXPECT_FLOAT_EQ(route[4].x, 0) << "the first lane runs to the far side";
  EXPECT_FLOAT_EQ(route[5].x, 0) << "the second comes back";
  EXPECT_FLOAT_EQ(route[5].y, 10);
  EXPECT_FLOAT_EQ(route.back().y, 20);
  for (std::size_t i = 0; i < route.size(); ++i) {
    EXPECT_FLOAT_EQ(route[i].z, c.height);
    EXPECT_EQ(route[i].viewpoint, std::int32_t(i)) << "every point may be given up like a viewpoint";
  }
  EXPECT_TRUE(lawnmower(Eigen::AlignedBox2f(), {0, 0}).empty());
}

TEST(RouteProgress, TrimsWhatWasFlownAndWhatWasGivenUp) {
  std::vector<planning::GlobalPathPoint> route;
  for (int i = 0; i < 4; ++i) route.push_back({float(5 * i), 0, 3, 0, 0, i});
  RouteProgress progress(1.0F);
  progress.reset(route);
  planning::UnreachablePoints none;
  progress.update({5.2F, 0.3F, 3}, none, 1.0F);  // at the second point: the first was flown too
  EXPECT_EQ(progress.left(), 2U);
  planning::GlobalPath out;
  progress.remaining(out);
  ASSERT_EQ(out.count, 2U);
  EXPECT_FLOAT_EQ(out.points[0].x, 10);
  planning::UnreachablePoints given_up;
  given_up.add(Eigen::Vector3d(10, 0.5, 3));
  progress.update({6, 0, 3}, given_up, 1.0F);
  EXPECT_EQ(progress.left(), 1U) << "the third was given up";
  progress.update({15, 0, 3.5F}, none, 1.0F);
  EXPECT_TRUE(progress.finished());
}

TEST(HeightFieldModel, WallsSeenFromBelowMakeOneClosedSolidWithTheRoofFilled) {
  // A 10 x 6 m building, 8 m tall: points on its four walls only.
  std::vector<Eigen::Vector3f> walls;
  for (float z = 0; z <= 8; z += 0.2F) {
    for (float x = 0; x <= 10; x += 0.2F) {
      walls.emplace_back(x, 0, z);
      walls.emplace_back(x, 6, z);
    }
    for (float y = 0; y <= 6; y += 0.2F) {
      walls.emplace_back(0, y, z);
      walls.emplace_back(10, y, z);
    }
  }
  planning::SurfaceMesh mesh;
  ASSERT_TRUE(height_field_mesh(walls, 0.5F, mesh).is_ok());
  planning::MeshCheck check;
  ASSERT_TRUE(planning::check_mesh(mesh, &check).is_ok());
  // One block, not a ring: its volume is the building's (within the cells' rounding).
  EXPECT_NEAR(std::abs(check.volume), 10.0 * 6.0 * 8.0, 0.25 * 10.0 * 6.0 * 8.0);
  std::vector<Eigen::Vector3f> nan_only{{std::nanf(""), 0, 0}};
  EXPECT_FALSE(height_field_mesh(nan_only, 0.5F, mesh).is_ok());
  std::vector<Eigen::Vector3f> huge{{0, 0, 0}, {1000, 0, 0}};
  const platform::Status too_big = height_field_mesh(huge, 0.5F, mesh);
  EXPECT_FALSE(too_big.is_ok());
  EXPECT_NE(too_big.message().find("columns"), std::string::npos) << too_big.message();
}

}  // namespace
}  // namespace flyco::sim_app
