// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <vector>

#include "flyco/mapping/predicted_obstacles.hpp"

namespace flyco::mapping {
namespace {

// A grid around the origin with 5 m clearance everywhere; cells with x < 0 observed, the rest
// never seen (as a roof under the drone is).
topics::ClearanceGrid open_grid() {
  topics::ClearanceGrid g;
  g.place(Eigen::Vector3f::Zero());
  for (int z = 0; z < g.size().z(); ++z)
    for (int y = 0; y < g.size().y(); ++y)
      for (int x = 0; x < g.size().x(); ++x) g.set(x, y, z, 5.0F, g.cell_centre(x, y, z).x() < 0.0F);
  return g;
}

// A predicted roof at z = -2 over x in [-4, 4], y in [-3, 3], every 0.1 m.
std::vector<Eigen::Vector3f> roof() {
  std::vector<Eigen::Vector3f> p;
  for (float x = -4; x <= 4; x += 0.1F)
    for (float y = -3; y <= 3; y += 0.1F) p.emplace_back(x, y, -2.0F);
  return p;
}

TEST(PredictedObstacles, AnUnseenPredictedRoofBecomesAnObstacle) {
  topics::ClearanceGrid g = open_grid();
  PredictedObstacles obstacles;
  EXPECT_GT(obstacles.apply(roof(), g), 100U);
  EXPECT_NEAR(g.clearance({2.0F, 0.0F, -1.5F}), 0.5F, 0.15F) << "half a metre above the unseen part";
  EXPECT_NEAR(g.clearance({2.0F, 0.0F, -1.0F}), 1.0F, 0.15F);
  EXPECT_NEAR(g.clearance({2.0F, 0.0F, 1.0F}), 5.0F, 1e-3F) << "beyond the radius nothing changes";
  EXPECT_NEAR(g.clearance({-2.0F, 0.0F, -1.5F}), 5.0F, 1e-3F) << "where the map observed the cells, it knows better";
  EXPECT_FALSE(g.known({2.0F, 0.0F, -1.5F})) << "lowering keeps what the map knew";
  EXPECT_TRUE(g.known({-2.0F, 0.0F, -1.5F}));
}

TEST(PredictedObstacles, LeavesTheGridAsItFindsItForTheNextCall) {
  topics::ClearanceGrid g = open_grid();
  PredictedObstacles obstacles;
  obstacles.apply(roof(), g);
  topics::ClearanceGrid fresh = open_grid();
  const std::vector<Eigen::Vector3f> none;
  EXPECT_EQ(obstacles.apply(none, fresh), 0U);
  EXPECT_NEAR(fresh.clearance({2.0F, 0.0F, -1.5F}), 5.0F, 1e-3F) << "no seed is left over from the last call";
  const std::vector<Eigen::Vector3f> outside{{100.0F, 0.0F, 0.0F}, {std::nanf(""), 0.0F, 0.0F}};
  EXPECT_EQ(obstacles.apply(outside, fresh), 0U);
}

}  // namespace
}  // namespace flyco::mapping
