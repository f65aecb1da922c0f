// SPDX-License-Identifier: Apache-2.0
// The free space the drone can reach: a room behind a window narrower than the drone is not,
// the same room behind a wide door is, unless the door is round the far side; a wall across the whole grid does not cut off its far
// side (a way round outside the grid is assumed), but a building the grid cuts is not entered
// from the cut; unmapped ground does not let the fill in
// under a building; and where the fill cannot judge (the drone boxed in, off the grid, NaN)
// nothing is ruled out.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <vector>

#include "box_clearance_grid.hpp"
#include "flyco/planning/reachable_space.hpp"

namespace flyco::planning {
namespace {

using Slab = flyco::test::ObstacleBox;

// A 0.3 m grid, 20 x 20 x 9 m, its low corner at (-10, -10, -3): the ground slab's top at z = 0.
// `observed` null: every cell observed.
topics::ClearanceGrid grid_of(const std::vector<Slab>& boxes, const std::function<bool(const Eigen::Vector3f&)>& observed = nullptr) {
  topics::ClearanceGrid grid({0.3F, {67, 67, 30}});
  flyco::test::fill_from_boxes(grid, Eigen::Vector3f(0.05F, 0.05F, 1.5F), boxes, observed);
  return grid;
}

using flyco::test::house;
const Slab kGround = flyco::test::kTestGround;

// The house with a 1 x 1 m window, on mapped ground.
topics::ClearanceGrid house_with_window() {
  std::vector<Slab> boxes = house(2.5F, 3.5F, 2.0F, 3.0F);
  boxes.push_back(kGround);
  return grid_of(boxes);
}
const Eigen::Vector3f kDrone(-5, 3, 2.5F);
const Eigen::Vector3f kRoom(3, 3, 2.5F);

TEST(ReachableSpace, ARoomBehindAWindowNarrowerThanTheDroneIsNotReachable) {
  const topics::ClearanceGrid grid = house_with_window();
  ReachableSpace space;
  space.fill(grid, kDrone);
  ASSERT_TRUE(space.judged());
  EXPECT_FALSE(space.reachable(kRoom));
  EXPECT_FALSE(space.reachable(Eigen::Vector3f(1.5F, 1.5F, 4.0F)));
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(8, 3, 2.5F)));   // behind the house, round it
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(3, 3, 7.0F)));   // above the roof
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(-1.2F, 3, 2.5F)));  // 1.2 m off the wall
  EXPECT_GT(space.reached_cells(), 0U);
}

TEST(ReachableSpace, TheSameRoomBehindAWideDoorIsReachable) {
  std::vector<Slab> boxes = house(1.5F, 4.5F, 0.0F, 3.5F);  // a 3 m wide, 3.5 m tall door
  boxes.push_back(kGround);
  const topics::ClearanceGrid grid = grid_of(boxes);
  ReachableSpace space;
  space.fill(grid, kDrone);
  ASSERT_TRUE(space.judged());
  EXPECT_TRUE(space.reachable(kRoom));
}

TEST(ReachableSpace, ARoomWhoseOnlyWayInIsRoundTheFarSideIsNotReachable) {
  // The wide door faces west; the drone is 2 m off the east wall. The way round to the door and
  // in is 21 m of steps for a room 5 m away: longer than 2 x 5 + 8 m, a way the local
  // planner's A* (3 m round its start-goal box) would not find.
  std::vector<Slab> boxes = house(1.5F, 4.5F, 0.0F, 3.5F);
  boxes.push_back(kGround);
  const topics::ClearanceGrid grid = grid_of(boxes);
  const Eigen::Vector3f east(8, 3, 2.5F);
  ReachableSpace space;
  space.fill(grid, east);
  ASSERT_TRUE(space.judged());
  EXPECT_FALSE(space.reachable(kRoom));
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(-2, 3, 2.5F)));  // before the door, round the house: 18 m for 10 m
  ReachableSpace any_detour({.detour_factor = 10.0F});
  any_detour.fill(grid, east);
  EXPECT_TRUE(any_detour.reachable(kRoom));  // what the bound is for
}

TEST(ReachableSpace, AWallAcrossTheWholeGridLeavesItsFarSideReachableRoundTheOutside) {
  // A wall at y in [1, 1.3], wall to wall and floor to ceiling of the grid.
  const topics::ClearanceGrid grid = grid_of({kGround, {{-20, 1, -5}, {20, 1.3F, 20}}});
  ReachableSpace space;
  space.fill(grid, Eigen::Vector3f(0, -4, 2.5F));
  ASSERT_TRUE(space.judged());
  EXPECT_TRUE(space.reached_box_face());
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(0, 5, 2.5F)));
  // In the wall itself there is no room for the drone.
  EXPECT_FALSE(space.reachable(Eigen::Vector3f(0, 1.15F, 2.5F)));
}

TEST(ReachableSpace, ABuildingTheGridCutsIsNotEnteredFromTheCut) {
  // A closed hall from x = 6 to 30: the grid (to x = 10) cuts it, and no scan saw its inside.
  const float t = 0.3F;
  const std::vector<Slab> hall = {kGround, {{6, 0, 0}, {30, t, 5}}, {{6, 6 - t, 0}, {30, 6, 5}}, {{6, 0, 0}, {6 + t, 6, 5}},
                                  {{6, 0, 5 - t}, {30, 6, 5}}};
  const auto outside = [](const Eigen::Vector3f& p) { return !(p.x() > 6.3F && p.y() > 0.3F && p.y() < 5.7F && p.z() < 4.7F); };
  ReachableSpace space;
  space.fill(grid_of(hall, outside), kDrone);  // a temporary grid: the queries do not read it
  ASSERT_TRUE(space.judged());
  EXPECT_TRUE(space.reached_box_face());
  EXPECT_FALSE(space.reachable(Eigen::Vector3f(8, 3, 2.5F)));
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(8, 8, 2.5F)));  // beside it
  // Taken as observed, the inside on the grid's face would count as open air round the outside.
  ReachableSpace naive;
  naive.fill(grid_of(hall), kDrone);
  EXPECT_TRUE(naive.reachable(Eigen::Vector3f(8, 3, 2.5F)));
}

TEST(ReachableSpace, UnmappedGroundDoesNotLetTheFillInUnderABuilding) {
  // A closed house with no floor, on ground mapped only west of x = -2: under the house and
  // east of that line nothing was seen, so the clearance there is large below the ground too.
  std::vector<Slab> boxes = house(2.5F, 3.5F, 2.0F, 3.0F);
  boxes.push_back({{-20, -20, -0.3F}, {-2, 20, 0}});
  const topics::ClearanceGrid grid = grid_of(boxes);
  ReachableSpace space;
  space.fill(grid, kDrone);
  ASSERT_TRUE(space.judged());
  EXPECT_FALSE(space.reachable(kRoom));
  ReachableSpace no_floor({.floor_height = -10.0F});
  no_floor.fill(grid, kDrone);
  EXPECT_TRUE(no_floor.reachable(kRoom));  // what the floor height is for
}

TEST(ReachableSpace, ADroneCloseToAWallStillReachesOpenSpace) {
  const topics::ClearanceGrid grid = house_with_window();
  ReachableSpace space;
  space.fill(grid, Eigen::Vector3f(-0.9F, 3, 2.5F));  // 0.6 m clearance: inside the margin, not the drone
  ASSERT_TRUE(space.judged());
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(-5, 3, 2.5F)));
  EXPECT_FALSE(space.reachable(kRoom));
}

TEST(ReachableSpace, NothingIsRuledOutWhereTheFillCannotJudge) {
  const topics::ClearanceGrid grid = house_with_window();
  std::vector<Slab> boxes = house(2.5F, 3.5F, 2.0F, 3.0F);
  boxes.push_back(kGround);
  ReachableSpace space;
  EXPECT_TRUE(space.reachable(kRoom));  // before any fill
  // Boxed in: a closed 1 m cube round the drone leaves it 0.5 m at most, less than its radius.
  const Eigen::Vector3f boxed(-5, 3, 2.5F);
  std::vector<Slab> cage = boxes;
  for (int axis = 0; axis < 3; ++axis)
    for (const float side : {-1.0F, 1.0F}) {
      Slab s{boxed - Eigen::Vector3f::Constant(0.6F), boxed + Eigen::Vector3f::Constant(0.6F)};
      (side < 0 ? s.hi : s.lo)[axis] = boxed[axis] + 0.5F * side;
      cage.push_back(s);
    }
  const topics::ClearanceGrid caged = grid_of(cage);
  space.fill(caged, boxed);
  EXPECT_FALSE(space.judged());
  EXPECT_TRUE(space.reachable(kRoom));
  space.fill(grid, Eigen::Vector3f(50, 50, 2.5F));  // off the grid
  EXPECT_FALSE(space.judged());
  space.fill(grid, Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 2.5F));
  EXPECT_FALSE(space.judged());
  EXPECT_TRUE(space.reachable(kRoom));
  // Judged again: off the grid is unknown, so reachable; a NaN point is not a place.
  space.fill(grid, kDrone);
  ASSERT_TRUE(space.judged());
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(30, 0, 2.5F)));
  EXPECT_TRUE(space.reachable(Eigen::Vector3f(1e30F, 0, 2.5F)));
  EXPECT_FALSE(space.reachable(Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 2.5F)));
}

}  // namespace
}  // namespace flyco::planning
