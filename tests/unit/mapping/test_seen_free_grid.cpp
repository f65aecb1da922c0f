// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <limits>

#include "flyco/mapping/seen_free_grid.hpp"
#include "small_window.hpp"

namespace flyco::mapping {
namespace {


// A wall at x = `x` (m), 2 m wide and 1.3 m tall, seen from `origin`, several scans so that
// the space in front is firmly free.
void see_wall(OccupancyMap& map, float x, const Eigen::Vector3f& origin) {
  std::vector<LabeledPoint> pts;
  for (float y = -1.0F; y <= 1.0F; y += 0.02F)
    for (float z = 0.2F; z <= 1.5F; z += 0.02F) pts.push_back({{x, y, z}, PointLabel::kTarget});
  for (int scan = 0; scan < 3; ++scan) map.integrate(pts, origin);
}

const Eigen::AlignedBox3f kEverywhere(Eigen::Vector3f::Constant(-100), Eigen::Vector3f::Constant(100));

// The wall at x = 3 m seen from the origin, and a grid anchored beside the sensor; `updated`:
// the grid has looked at the map once.
struct SeenWall {
  OccupancyMap map{test::small_window()};
  SeenFreeGrid grid{{}, map.resolution()};
  explicit SeenWall(bool updated = false) {
    grid.anchor({0, 0, 1});
    see_wall(map, 3.0F, {0, 0, 0.85F});
    if (updated) grid.update(map, kEverywhere);
  }
};
const Eigen::Vector3d kInFront(1.75, 0.25, 0.75);  // a cell between the sensor and the wall

TEST(SeenFreeGrid, SpaceTheRaysCrossedIsFreeAndTheWallAndWhatLiesBehindAreNot) {
  SeenWall s;
  auto& [map, grid] = s;
  const SeenFreeUpdate u = grid.update(map, kEverywhere);
  EXPECT_GT(u.became_free, 0U);
  EXPECT_TRUE(grid.is_free({1.75, 0.25, 0.75})) << "between the sensor and the wall";
  EXPECT_FALSE(grid.is_free({3.0, 0.0, 0.75})) << "the wall";
  EXPECT_FALSE(grid.is_free({4.25, 0.25, 0.75})) << "behind the wall: never seen";
  EXPECT_FALSE(grid.is_free({1.75, 3.25, 0.75})) << "beside it: no ray went there";
}

TEST(SeenFreeGrid, KeepsWhatScrolledOutOfTheWindowAndForgetsNothingThatScrollsBackInUnknown) {
  SeenWall s(true);
  auto& [map, grid] = s;
  ASSERT_TRUE(grid.is_free(kInFront));
  map.recenter({30, 0, 1});  // the seen space leaves the window
  ASSERT_FALSE(map.in_window({1.75F, 0.25F, 0.75F}));
  grid.update(map, kEverywhere);
  EXPECT_TRUE(grid.is_free({1.75, 0.25, 0.75})) << "the window forgot it, the grid must not";
  map.recenter({0, 0, 1});  // back, now unknown in the window
  grid.update(map, kEverywhere);
  EXPECT_TRUE(grid.is_free({1.75, 0.25, 0.75})) << "unknown voxels leave a cell as it was";
}

TEST(SeenFreeGrid, ACellTurnsBackWhenAnyOfItsVoxelsIsSeenOccupied) {
  SeenWall s(true);
  auto& [map, grid] = s;
  ASSERT_TRUE(grid.is_free(kInFront));
  see_wall(map, 1.72F, {0, 0, 0.85F});  // a nearer surface inside that cell
  const SeenFreeUpdate u = grid.update(map, kEverywhere);
  EXPECT_GT(u.became_not_free, 0U);
  EXPECT_FALSE(grid.is_free({1.75, 0.25, 0.75}));
}

TEST(SeenFreeGrid, OnlyCellsWhollyInsideTheRegionAreUpdated) {
  SeenWall s;
  auto& [map, grid] = s;
  // x from 1.5 to 2.1 m holds one whole 0.5 m cell (1.5-2.0); the one from 2.0 m sticks out.
  grid.update(map, Eigen::AlignedBox3f(Eigen::Vector3f(1.5F, -1, 0), Eigen::Vector3f(2.1F, 1, 1.5F)));
  EXPECT_TRUE(grid.is_free({1.75, 0.25, 0.75}));
  EXPECT_FALSE(grid.is_free({2.25, 0.25, 0.75}));
  grid.update(map, kEverywhere);
  EXPECT_TRUE(grid.is_free({2.25, 0.25, 0.75})) << "free once the region holds it";
}

TEST(SeenFreeGrid, BeforeAnchoringBeyondItsEdgeAndForNonFinitePointsNothingIsFree) {
  OccupancyMap map(test::small_window());
  SeenFreeGrid grid({.cell = 0.5F, .size_cells = {8, 8, 8}}, map.resolution());
  see_wall(map, 3.0F, {0, 0, 0.85F});
  EXPECT_EQ(grid.update(map, kEverywhere).cells_visited, 0U);
  EXPECT_FALSE(grid.is_free({1.75, 0.25, 0.75}));
  grid.anchor({0, 0, 1});  // 4 m a side around it: x from -2 to 2 m
  grid.update(map, kEverywhere);
  EXPECT_TRUE(grid.is_free({1.75, 0.25, 0.75}));
  EXPECT_FALSE(grid.is_free({2.25, 0.25, 0.75})) << "free in the map, but beyond the grid";
  EXPECT_FALSE(grid.is_free({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
  EXPECT_EQ(grid.cell(), 0.5F);
  SeenFreeGrid none;  // no cells (a request without the map's free space)
  none.anchor({0, 0, 1});
  EXPECT_FALSE(none.anchored());
  EXPECT_EQ(none.update(map, kEverywhere).cells_visited, 0U);
  EXPECT_FALSE(none.is_free({1.75, 0.25, 0.75}));
}

}  // namespace
}  // namespace flyco::mapping
