// SPDX-License-Identifier: Apache-2.0
// A* refinement of the local path: through the only gap in a wall, every returned edge free
// along its length, and a clear error (no path) for a start in an obstacle, a closed wall, NaN
// or unknown space that may not be entered.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "flyco/planning/grid_astar.hpp"

namespace flyco::planning {
namespace {

struct Box {
  Eigen::Vector3f lo, hi;
};

// Obstacles as boxes; the distance to the nearest is the clearance.
class BoxMap final : public LocalMap {
 public:
  explicit BoxMap(std::vector<Box> boxes, float known_below_x = std::numeric_limits<float>::infinity())
      : boxes_(std::move(boxes)), known_below_x_(known_below_x) {}
  float clearance(const Eigen::Vector3f& p) const override {
    float best = 10.0F;
    for (const Box& b : boxes_) best = std::min(best, (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0F).norm());
    return best;
  }
  bool known(const Eigen::Vector3f& p) const override { return p.x() < known_below_x_; }

 private:
  std::vector<Box> boxes_;
  float known_below_x_;
};

// A 0.4 m wall at x = 4 with a 2 x 2 m door at y in [1, 3], z in [1, 3].
std::vector<Box> wall_with_door() {
  const float x0 = 4.0F, x1 = 4.4F;
  return {{{x0, -10, -1}, {x1, 1, 10}},  {{x0, 3, -1}, {x1, 10, 10}},
          {{x0, 1, -1}, {x1, 3, 1}},     {{x0, 1, 3}, {x1, 3, 10}}};
}

TEST(GridAstar, GoesThroughTheDoorWithEveryEdgeFree) {
  const BoxMap map(wall_with_door());
  GridAstar astar;
  std::vector<Eigen::Vector3f> path;
  const Eigen::Vector3f start(0, 0, 2), goal(8, 0, 2);
  ASSERT_FALSE(astar.segment_free(map, start, goal));
  ASSERT_TRUE(astar.search(map, start, goal, path).is_ok());
  ASSERT_GE(path.size(), 3U);
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  bool through_door = false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_TRUE(astar.segment_free(map, path[i], path[i + 1])) << path[i].transpose() << " -> " << path[i + 1].transpose();
    // Where the path crosses the wall's plane it is inside the door.
    const Eigen::Vector3f& a = path[i];
    const Eigen::Vector3f& b = path[i + 1];
    if ((a.x() - 4.2F) * (b.x() - 4.2F) < 0) {
      const Eigen::Vector3f c = a + (b - a) * ((4.2F - a.x()) / (b.x() - a.x()));
      EXPECT_GT(c.y(), 1.0F);
      EXPECT_LT(c.y(), 3.0F);
      through_door = true;
    }
  }
  EXPECT_TRUE(through_door);
  EXPECT_GT(astar.expanded(), 0U);
  // The buffers are clean: the same search again gives the same path.
  std::vector<Eigen::Vector3f> again;
  ASSERT_TRUE(astar.search(map, start, goal, again).is_ok());
  EXPECT_EQ(again.size(), path.size());
}

TEST(GridAstar, RefusesWhatCannotBeFlownWithTheReason) {
  GridAstar astar;
  std::vector<Eigen::Vector3f> path;
  const BoxMap closed({{{4, -10, -1}, {4.4F, 10, 10}}});
  auto s = astar.search(closed, {0, 0, 2}, {8, 0, 2}, path);
  EXPECT_NE(s.message().find("no free path"), std::string::npos) << s.message();
  EXPECT_TRUE(path.empty());
  s = astar.search(closed, {4.2F, 0, 2}, {8, 0, 2}, path);
  EXPECT_NE(s.message().find("start"), std::string::npos) << s.message();
  s = astar.search(closed, {0, 0, std::numeric_limits<float>::quiet_NaN()}, {8, 0, 2}, path);
  EXPECT_NE(s.message().find("not finite"), std::string::npos) << s.message();
  // Unknown beyond x = 3: allowed by default, refused when unknown space is not free.
  const BoxMap half_seen({}, 3.0F);
  EXPECT_TRUE(astar.search(half_seen, {0, 0, 2}, {6, 0, 2}, path).is_ok());
  AstarOptions cautious;
  cautious.unknown_is_free = false;
  GridAstar careful(cautious);
  s = careful.search(half_seen, {0, 0, 2}, {6, 0, 2}, path);
  EXPECT_NE(s.message().find("goal"), std::string::npos) << s.message();
  // Too far apart for the grid.
  AstarOptions small;
  small.max_cells = 1000;
  GridAstar tiny(small);
  s = tiny.search(half_seen, {0, 0, 2}, {2.9F, 0, 2}, path);
  EXPECT_NE(s.message().find("exceeds"), std::string::npos) << s.message();
}

TEST(GridAstar, AStartNearerThanTheDroneRadiusFindsItsWayOutButNotCloser) {
  // The map shows the drone 0.4 m from a wall (nearer than its 0.55 m radius: a gust, or a
  // predicted surface standing in for what the LiDAR has not seen). The search leaves; every
  // cell it passes is at least as far from the wall as the start, less the grid's tolerance.
  const BoxMap wall({{{4, -10, -1}, {4.4F, 10, 10}}});
  GridAstar astar;
  std::vector<Eigen::Vector3f> path;
  const Eigen::Vector3f start(3.6F, 0, 2);
  const auto s = astar.search(wall, start, {0, 3, 2}, path);
  ASSERT_TRUE(s.is_ok()) << s.message();
  for (const Eigen::Vector3f& p : path) EXPECT_GE(wall.clearance(p), 0.4F - 0.03F);
  // From inside the wall there is still no way out.
  EXPECT_FALSE(astar.search(wall, {4.2F, 0, 2}, {0, 3, 2}, path).is_ok());
}

}  // namespace
}  // namespace flyco::planning
