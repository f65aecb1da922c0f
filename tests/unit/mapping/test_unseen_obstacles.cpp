// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <vector>

#include "flyco/mapping/unseen_obstacles.hpp"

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

TEST(UnseenObstacles, AnUnseenPredictedRoofBecomesAnObstacle) {
  topics::ClearanceGrid g = open_grid();
  UnseenObstacles obstacles;
  EXPECT_GT(obstacles.apply(roof(), g), 100U);
  EXPECT_NEAR(g.clearance({2.0F, 0.0F, -1.5F}), 0.5F, 0.15F) << "half a metre above the unseen part";
  EXPECT_NEAR(g.clearance({2.0F, 0.0F, -1.0F}), 1.0F, 0.15F);
  EXPECT_NEAR(g.clearance({2.0F, 0.0F, 1.0F}), 5.0F, 1e-3F) << "beyond the radius nothing changes";
  EXPECT_NEAR(g.clearance({-2.0F, 0.0F, -1.5F}), 5.0F, 1e-3F) << "where the map observed the cells, it knows better";
  EXPECT_FALSE(g.known({2.0F, 0.0F, -1.5F})) << "lowering keeps what the map knew";
  EXPECT_TRUE(g.known({-2.0F, 0.0F, -1.5F}));
}

TEST(UnseenObstacles, LeavesTheGridAsItFindsItForTheNextCall) {
  topics::ClearanceGrid g = open_grid();
  UnseenObstacles obstacles;
  obstacles.apply(roof(), g);
  topics::ClearanceGrid fresh = open_grid();
  const std::vector<Eigen::Vector3f> none;
  EXPECT_EQ(obstacles.apply(none, fresh), 0U);
  EXPECT_NEAR(fresh.clearance({2.0F, 0.0F, -1.5F}), 5.0F, 1e-3F) << "no seed is left over from the last call";
  const std::vector<Eigen::Vector3f> outside{{100.0F, 0.0F, 0.0F}, {std::nanf(""), 0.0F, 0.0F}};
  EXPECT_EQ(obstacles.apply(outside, fresh), 0U);
}

// Seen free down to z = -2 everywhere (the ground below that unknown), except a patch at
// x, y in [3, 5] where the scans saw free only down to z = 1: below it lies what a roof would.
topics::ClearanceGrid seen_down_to(float floor, float patch_floor) {
  topics::ClearanceGrid g;
  g.place(Eigen::Vector3f::Zero());
  for (int z = 0; z < g.size().z(); ++z)
    for (int y = 0; y < g.size().y(); ++y)
      for (int x = 0; x < g.size().x(); ++x) {
        const Eigen::Vector3f c = g.cell_centre(x, y, z);
        const bool patch = c.x() >= 3 && c.x() <= 5 && c.y() >= 3 && c.y() <= 5;
        g.set(x, y, z, 5.0F, c.z() >= (patch ? patch_floor : floor));
      }
  return g;
}

Eigen::AlignedBox2f everywhere_box() { return {Eigen::Vector2f(-50, -50), Eigen::Vector2f(50, 50)}; }

TEST(UnseenObstacles, UnderTheLidarsLowerEdgeOnlyWhatWasSeenFreeIsFree) {
  topics::ClearanceGrid g = seen_down_to(-2.0F, 1.0F);
  UnseenObstacles obstacles;
  obstacles.begin(g);
  const Eigen::Vector3f drone(0, 0, 2);
  EXPECT_GT(obstacles.add_blind_floor(drone, everywhere_box(), 100.0F, g), 1000U);
  obstacles.lower(g);
  EXPECT_GT(obstacles.last().lowered_cells, obstacles.last().floor_seeds);
  // Over the patch the floor is at z = 1: half a metre above it the drone is too close.
  EXPECT_NEAR(g.clearance({4.0F, 4.0F, 1.5F}), 0.5F, 0.15F);
  EXPECT_NEAR(g.clearance({4.0F, 4.0F, 3.5F}), 5.0F, 1e-3F) << "level with the drone nothing changes";
  // Elsewhere the scans saw free down to -2: a metre above that is clear of the floor.
  EXPECT_NEAR(g.clearance({-4.0F, 2.0F, -0.4F}), 5.0F, 1e-3F);
  EXPECT_NEAR(g.clearance({-4.0F, 2.0F, -1.5F}), 0.5F, 0.15F);
  EXPECT_TRUE(g.known({4.0F, 4.0F, 1.5F})) << "lowering keeps what the map knew";

  // A structure whose top is at z = -1.5: no floor above it, so the patch's floor (at 1) goes.
  topics::ClearanceGrid low = seen_down_to(-2.0F, 1.0F);
  obstacles.begin(low);
  obstacles.add_blind_floor(drone, everywhere_box(), -1.5F, low);
  obstacles.lower(low);
  EXPECT_NEAR(low.clearance({4.0F, 4.0F, 1.5F}), 5.0F, 1e-3F);
  EXPECT_NEAR(low.clearance({4.0F, 4.0F, -1.0F}), 0.5F, 0.15F) << "below the ceiling, unseen space is a floor again";
}

TEST(UnseenObstacles, NoFloorAboveTheLowerEdgeOutsideTheFootprintNorUnderAnObstacleTheMapHas) {
  // Nothing observed at all: the floor follows the LiDAR's lower edge, -7 degrees from the drone.
  topics::ClearanceGrid g;
  g.place(Eigen::Vector3f::Zero());
  for (int z = 0; z < g.size().z(); ++z)
    for (int y = 0; y < g.size().y(); ++y)
      for (int x = 0; x < g.size().x(); ++x) g.set(x, y, z, 5.0F, false);
  UnseenObstacles obstacles;
  obstacles.begin(g);
  const Eigen::AlignedBox2f east(Eigen::Vector2f(2, -50), Eigen::Vector2f(50, 50));
  obstacles.add_blind_floor({0, 0, 2}, east, 100.0F, g);
  obstacles.lower(g);
  // 8 m out the edge is at 2 - 8 tan(7 deg) = 1.02 m: 1.5 m up is above it, 1.5 m below is not.
  EXPECT_NEAR(g.clearance({8.0F, 0.0F, 2.52F}), 1.5F, 0.3F);
  EXPECT_NEAR(g.clearance({8.0F, 0.0F, 3.6F}), 5.0F, 1e-3F) << "within the LiDAR's view unknown stays free";
  EXPECT_NEAR(g.clearance({-6.0F, 0.0F, 0.0F}), 5.0F, 1e-3F) << "outside the footprint unknown stays free";
  obstacles.begin(g);
  obstacles.add_blind_floor({0, 0, 2}, everywhere_box(), 100.0F, g);
  obstacles.lower(g);
  EXPECT_NEAR(g.clearance({0.0F, 0.0F, 2.0F}), 0.6F, 0.2F) << "under the drone the floor keeps its body's distance";

  // The map's ground: the cells at z = -1.1 known and occupied, free above them. No floor.
  for (int z = 0; z < g.size().z(); ++z)
    for (int y = 0; y < g.size().y(); ++y)
      for (int x = 0; x < g.size().x(); ++x) {
        const float cz = g.cell_centre(x, y, z).z();
        g.set(x, y, z, std::max(0.0F, cz + 1.0F), cz >= -1.2F);
      }
  obstacles.begin(g);
  EXPECT_EQ(obstacles.add_blind_floor({0, 0, 2}, everywhere_box(), 100.0F, g), 0U);
  EXPECT_EQ(obstacles.add_blind_floor({std::nanf(""), 0, 2}, everywhere_box(), 100.0F, g), 0U);
  EXPECT_EQ(obstacles.add_blind_floor({0, 0, 2}, Eigen::AlignedBox2f(), 100.0F, g), 0U) << "no footprint, no floor";
}

}  // namespace
}  // namespace flyco::mapping
