// SPDX-License-Identifier: Apache-2.0
// The way home's height: the mission's floor over low ground, the structure's top plus the
// clearance over a taller one (the house row's 7.7 m ridge against a 6 m return).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "return_height.hpp"

namespace flyco::sim_app {
namespace {

TEST(ReturnHeight, ClimbsAboveAStructureTallerThanTheReturnHeight) {
  const std::vector<Eigen::Vector3f> shed{{0, 0, 0}, {1, 1, 3.5F}, {2, 0, 4.9F}};
  EXPECT_NEAR(return_height(6.0, shed, 2.0), 6.9, 1e-5) << "4.9 m top + 2 m";
  const std::vector<Eigen::Vector3f> low{{0, 0, 1.0F}, {3, 0, 2.0F}};
  EXPECT_DOUBLE_EQ(return_height(6.0, low, 2.0), 6.0) << "the floor over a low one";
  const std::vector<Eigen::Vector3f> house{{30, 0, 7.7F}, {0, 0, std::numeric_limits<float>::quiet_NaN()}};
  EXPECT_NEAR(return_height(6.0, house, 2.0), 9.7, 1e-5) << "a NaN point is skipped";
  EXPECT_DOUBLE_EQ(return_height(6.0, {}, 2.0), 6.0) << "no prediction: the floor";
}

TEST(ReturnHeight, ALandingHereWouldComeDownOnTheStructureWhenSomeOfItIsBelow) {
  const std::vector<Eigen::Vector3f> roof{{30, 0, 7.7F}, {31, 0, 6.0F}, {0, 0, std::numeric_limits<float>::quiet_NaN()}};
  EXPECT_TRUE(over_structure({30.5, 0.8, 9.0}, roof, 1.5)) << "the ridge 0.9 m aside, below";
  EXPECT_FALSE(over_structure({33.0, 0.0, 9.0}, roof, 1.5)) << "2 m past the eave: open ground";
  EXPECT_FALSE(over_structure({30.0, 0.0, 5.0}, roof, 1.5)) << "a point above the drone is not below it";
  EXPECT_FALSE(over_structure({0.0, 0.0, 9.0}, roof, 1.5)) << "a NaN point is skipped";
  EXPECT_FALSE(over_structure({30.0, 0.0, std::numeric_limits<double>::quiet_NaN()}, roof, 1.5));
}

// A water tower's tank, 5 m in radius, its underside at 16 m, on legs at (28 +- 3, +-3) from the
// ground to the tank (the prediction's points every 0.5 m).
std::vector<Eigen::Vector3f> tank_on_legs() {
  std::vector<Eigen::Vector3f> out;
  for (float x = -5; x <= 5.001F; x += 0.5F)
    for (float y = -5; y <= 5.001F; y += 0.5F)
      if (x * x + y * y <= 25.0F) out.emplace_back(28 + x, y, 16.0F), out.emplace_back(28 + x, y, 23.0F);
  for (float sx : {-3.0F, 3.0F})
    for (float sy : {-3.0F, 3.0F})
      for (float z = 0; z < 16.0F; z += 0.5F) out.emplace_back(28 + sx, sy, z);
  return out;
}

TEST(ReturnHeight, UnderATankTheWayHomeFliesLevelOutFromUnderItBeforeItClimbs) {
  const auto tower = tank_on_legs();
  const Eigen::Vector2d home(0, 0);
  const auto out = way_out_from_under({28.7, 0.5, 14.6}, home, tower, 1.0, 2.0);
  ASSERT_TRUE(out.has_value());
  EXPECT_DOUBLE_EQ(out->z(), 14.6) << "level";
  const double from_axis = (out->head<2>() - Eigen::Vector2d(28, 0)).norm();
  EXPECT_GT(from_axis, 7.0 - 0.05) << "2 m clear of the tank's 5 m rim";
  EXPECT_LT(from_axis, 7.0 + 0.6) << "and no farther than a step past it";
  EXPECT_LT(out->x(), 28.7) << "toward home";
  EXPECT_NEAR(out->y() / out->x(), 0.5 / 28.7, 1e-3) << "on the straight line home";
  // Above the tank, or 2 m beside a wall (farther than the overhead radius), the climb is where it is.
  EXPECT_EQ(*way_out_from_under({28.0, 0.0, 25.0}, home, tower, 1.0, 2.0), Eigen::Vector3d(28.0, 0.0, 25.0));
  std::vector<Eigen::Vector3f> wall;
  for (float y = -5; y <= 5.001F; y += 0.5F)
    for (float z = 0; z <= 10.001F; z += 0.5F) wall.emplace_back(10.0F, y, z);
  EXPECT_EQ(*way_out_from_under({12.0, 0.0, 5.0}, home, wall, 1.0, 2.0), Eigen::Vector3d(12.0, 0.0, 5.0)) << "2 m beside a wall";
  EXPECT_EQ(*way_out_from_under({5.0, 0.0, 5.0}, home, {}, 1.0, 2.0), Eigen::Vector3d(5.0, 0.0, 5.0)) << "no prediction";
  // Home under the tank as well: no way out on the line home.
  EXPECT_FALSE(way_out_from_under({28.7, 0.5, 14.6}, Eigen::Vector2d(28, 0), tower, 1.0, 2.0).has_value());
  EXPECT_FALSE(way_out_from_under({std::nan(""), 0.5, 14.6}, home, tower, 1.0, 2.0).has_value());
}

}  // namespace
}  // namespace flyco::sim_app
