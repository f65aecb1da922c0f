// SPDX-License-Identifier: Apache-2.0
// The way home's height: the mission's floor over low ground, the structure's top plus the
// clearance over a taller one (the house row's 7.7 m ridge against a 6 m return).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace flyco::sim_app
