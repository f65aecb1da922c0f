// SPDX-License-Identifier: Apache-2.0
// The reachable space the closed loop's planner uses: a gap in a wall that no scan has seen
// is closed by the prediction's surface there, as the local planner's A* finds it; a door the
// map has seen open stays open whatever the prediction says across it.
#include <gtest/gtest.h>

#include <vector>

#include "box_clearance_grid.hpp"
#include "reachable_with_prediction.hpp"

namespace flyco::sim_app {
namespace {

using Slab = flyco::test::ObstacleBox;

const topics::ClearanceGridConfig kGrid{0.3F, {67, 67, 30}};  // 20 x 20 x 9 m

// Clearance from `boxes`; a cell is observed unless it lies in `unseen`.
topics::ClearanceGrid map_grid(const std::vector<Slab>& boxes, const Slab& unseen) {
  topics::ClearanceGrid grid(kGrid);
  flyco::test::fill_from_boxes(grid, Eigen::Vector3f(0.05F, 0.05F, 1.5F), boxes, [&](const Eigen::Vector3f& p) {
    return !((p.array() >= unseen.lo.array()).all() && (p.array() <= unseen.hi.array()).all());
  });
  return grid;
}

// The house with a 3 m wide, 3.5 m tall opening in its west wall (x = 0), on mapped ground.
std::vector<Slab> house_with_opening() {
  std::vector<Slab> boxes = flyco::test::house(1.5F, 4.5F, 0.0F, 3.5F);
  boxes.push_back(flyco::test::kTestGround);
  return boxes;
}

// The prediction's surface points over the whole west wall, opening included, every 0.2 m.
std::vector<Eigen::Vector3f> predicted_west_wall() {
  std::vector<Eigen::Vector3f> points;
  for (float y = 0.1F; y < 6; y += 0.2F)
    for (float z = 0.1F; z < 5; z += 0.2F) points.emplace_back(0.0F, y, z);
  return points;
}

const Eigen::Vector3f kDrone(-5, 3, 2.5F);
const Eigen::Vector3f kRoom(3, 3, 2.5F);
const planning::ReachableSpaceOptions kOptions{.safe_radius = 1.0F};  // flyco-sim's A*

TEST(ReachableWithPrediction, AnUnseenGapIsClosedByThePredictedWall) {
  // The opening is where no scan looked (the inside of the house too): the map has nothing there.
  const topics::ClearanceGrid map = map_grid(house_with_opening(), {{-0.6F, 1.2F, -1}, {6, 6, 4}});
  ReachableWithPrediction reach(kGrid, kOptions);
  reach.update(map, {}, kDrone);
  ASSERT_TRUE(reach.space().judged());
  EXPECT_TRUE(reach.space().reachable(kRoom)) << "on the map alone the gap is open";
  const std::vector<Eigen::Vector3f> wall = predicted_west_wall();
  reach.update(map, wall, kDrone);
  ASSERT_TRUE(reach.space().judged());
  EXPECT_FALSE(reach.space().reachable(kRoom));
  EXPECT_TRUE(reach.space().reachable(Eigen::Vector3f(-3, 3, 2.5F)));
  EXPECT_TRUE(reach.space().reachable(Eigen::Vector3f(9, 3, 2.5F)));  // round the house
}

TEST(ReachableWithPrediction, ADoorTheMapSawOpenStaysOpen) {
  // All observed: the prediction's wall across the door is wrong there, and the map says so.
  const topics::ClearanceGrid map = map_grid(house_with_opening(), {{100, 100, 100}, {101, 101, 101}});
  ReachableWithPrediction reach(kGrid, kOptions);
  const std::vector<Eigen::Vector3f> wall = predicted_west_wall();
  reach.update(map, wall, kDrone);
  ASSERT_TRUE(reach.space().judged());
  EXPECT_TRUE(reach.space().reachable(kRoom));
}

}  // namespace
}  // namespace flyco::sim_app
