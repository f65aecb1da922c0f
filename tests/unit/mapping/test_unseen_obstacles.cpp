// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "flyco/mapping/unseen_obstacles.hpp"

namespace flyco::mapping {
namespace {

// Sets every cell of `g` from its centre: cell(centre) gives {clearance, known}.
template <class Cell>
void fill(topics::ClearanceGrid& g, Cell&& cell) {
  for (int z = 0; z < g.size().z(); ++z)
    for (int y = 0; y < g.size().y(); ++y)
      for (int x = 0; x < g.size().x(); ++x) {
        const auto [clearance, known] = cell(g.cell_centre(x, y, z));
        g.set(x, y, z, clearance, known);
      }
}

// A grid placed around the origin, every cell from `cell` as fill() takes it.
template <class Cell>
topics::ClearanceGrid grid_of(Cell&& cell) {
  topics::ClearanceGrid g;
  g.place(Eigen::Vector3f::Zero());
  fill(g, cell);
  return g;
}

// A grid around the origin with 5 m clearance everywhere; cells with x < 0 observed, the rest
// never seen (as a roof under the drone is).
topics::ClearanceGrid open_grid() {
  return grid_of([](const Eigen::Vector3f& c) { return std::pair(5.0F, c.x() < 0.0F); });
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
  return grid_of([&](const Eigen::Vector3f& c) {
    const bool patch = c.x() >= 3 && c.x() <= 5 && c.y() >= 3 && c.y() <= 5;
    return std::pair(5.0F, c.z() >= (patch ? patch_floor : floor));
  });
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

// An inverted Mid-360 sees up to +7 degrees only: over the structure, unseen space above that
// edge is an obstacle up to the structure's top, and what the scans saw free stays free.
TEST(UnseenObstacles, AboveAnInvertedLidarsUpperEdgeOnlyWhatWasSeenFreeIsFreeOverTheStructure) {
  // Seen free up to z = 4 over a patch at x, y in [-6, -4]; never seen elsewhere.
  topics::ClearanceGrid g = grid_of([](const Eigen::Vector3f& c) {
    return std::pair(5.0F, c.x() >= -6 && c.x() <= -4 && c.y() >= -1 && c.y() <= 1 && c.z() <= 4.0F);
  });
  UnseenObstaclesConfig config;
  config.upper_fov_deg = 7.0F;
  config.ceiling_band = 100.0F;      // every unseen cell counts as beside a wall here
  config.ceiling_above_body = 0.6F;
  UnseenObstacles obstacles(config);
  obstacles.begin(g);
  const Eigen::AlignedBox2f west_and_east(Eigen::Vector2f(-50, -50), Eigen::Vector2f(50, 50));
  EXPECT_GT(obstacles.add_blind_ceiling({0, 0, 2}, west_and_east, 100.0F, g), 1000U);
  obstacles.lower(g);
  // 8 m out the edge is at 2 + 8 tan(7 deg) = 2.98 m: half a metre under it the drone is too close.
  EXPECT_NEAR(g.clearance({8.0F, 0.0F, 2.5F}), 0.5F, 0.15F);
  EXPECT_NEAR(g.clearance({8.0F, 0.0F, 0.5F}), 5.0F, 1e-3F) << "below the edge, within the LiDAR's view, unknown stays free";
  EXPECT_NEAR(g.clearance({0.0F, 0.0F, 2.0F}), 0.6F, 0.2F) << "over the drone the ceiling keeps its body's distance";
  // Over the patch the scans saw free up to 4 m: the ceiling starts above it.
  EXPECT_NEAR(g.clearance({-5.0F, 0.0F, 3.0F}), 1.1F, 0.2F);
  EXPECT_NEAR(g.clearance({-5.0F, 0.0F, 4.5F}), 0.4F, 0.15F) << "the first unseen cells, above 4 m";

  // Outside the footprint, and above the structure's top, unknown stays free.
  topics::ClearanceGrid h = grid_of([](const Eigen::Vector3f&) { return std::pair(5.0F, false); });
  obstacles.begin(h);
  // The top at 2.9 m: the edge (at least 0.6 m over the drone) passes it 7.3 m out, and no
  // column beyond gets a ceiling.
  obstacles.add_blind_ceiling({0, 0, 2}, Eigen::AlignedBox2f(Eigen::Vector2f(2, -50), Eigen::Vector2f(50, 50)), 2.9F, h);
  obstacles.lower(h);
  EXPECT_NEAR(h.clearance({-6.0F, 0.0F, 3.0F}), 5.0F, 1e-3F) << "outside the footprint";
  EXPECT_NEAR(h.clearance({3.0F, 0.0F, 3.2F}), 0.5F, 0.15F) << "inside it, under the top";
  EXPECT_NEAR(h.clearance({10.0F, 0.0F, 3.0F}), 5.0F, 1e-3F) << "where the edge is above the top";
}

// A wall whose face is at x = 1 was seen up to z = 1 and nothing above it (an inverted LiDAR
// beside it): climbing next to it meets the ceiling, 3.5 m out the unseen space is free.
TEST(UnseenObstacles, TheBlindCeilingStandsOnlyBesideWhatTheMapHas) {
  topics::ClearanceGrid g = grid_of([](const Eigen::Vector3f& c) {
    const float dx = std::max({0.0F, 1.0F - c.x(), c.x() - 1.2F}), dz = std::max(0.0F, c.z() - 1.0F);
    return std::pair(std::hypot(dx, dz), c.z() <= 1.0F);
  });
  UnseenObstaclesConfig config;
  config.upper_fov_deg = 7.0F;
  UnseenObstacles obstacles(config);
  obstacles.begin(g);
  const Eigen::Vector3f drone(0.1F, 0.0F, 0.0F);  // 0.9 m from the face
  EXPECT_GT(obstacles.add_blind_ceiling(drone, everywhere_box(), 4.0F, g), 0U);
  obstacles.lower(g);
  EXPECT_NEAR(g.clearance({0.1F, 0.0F, 0.0F}), 0.9F, 0.05F) << "level flight keeps the wall's own clearance";
  EXPECT_LT(g.clearance({0.1F, 0.0F, 1.0F}), 0.45F) << "a metre up beside the wall the ceiling is in the way";
  EXPECT_NEAR(g.clearance({-2.5F, 0.0F, 2.0F}), std::hypot(3.5F, 1.0F), 0.05F) << "3.5 m out, unseen is free";
}

TEST(UnseenObstacles, NoFloorAboveTheLowerEdgeOutsideTheFootprintNorUnderAnObstacleTheMapHas) {
  // Nothing observed at all: the floor follows the LiDAR's lower edge, -7 degrees from the drone.
  topics::ClearanceGrid g = grid_of([](const Eigen::Vector3f&) { return std::pair(5.0F, false); });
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
  fill(g, [](const Eigen::Vector3f& c) { return std::pair(std::max(0.0F, c.z() + 1.0F), c.z() >= -1.2F); });
  obstacles.begin(g);
  EXPECT_EQ(obstacles.add_blind_floor({0, 0, 2}, everywhere_box(), 100.0F, g), 0U);
  EXPECT_EQ(obstacles.add_blind_floor({std::nanf(""), 0, 2}, everywhere_box(), 100.0F, g), 0U);
  EXPECT_EQ(obstacles.add_blind_floor({0, 0, 2}, Eigen::AlignedBox2f(), 100.0F, g), 0U) << "no footprint, no floor";
}

}  // namespace
}  // namespace flyco::mapping
