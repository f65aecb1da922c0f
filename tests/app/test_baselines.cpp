// SPDX-License-Identifier: Apache-2.0
// The baselines' pieces. Two-stage: the lawnmower covers its area lane by lane from the corner
// nearest the drone, route progress trims what was flown or given up, and the height-field
// model of a building's walls alone (its roof never seen) comes out as one closed solid.
// Exploration: frontiers and unseen surfaces in the box become goals, nearest first, and a
// frontier visited, a surface seen or a goal given up is done.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "frontier_explorer.hpp"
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

struct CellState {
  float clearance;
  bool known;
};

// A grid of 0.3 m cells centred on `centre`, each cell as `state(its centre)` says.
template <class State>
topics::ClearanceGrid grid_of(const Eigen::Vector3i& size, const Eigen::Vector3f& centre, State state) {
  topics::ClearanceGrid g({0.3F, size});
  g.place(centre);
  for (int z = 0; z < g.size().z(); ++z)
    for (int y = 0; y < g.size().y(); ++y)
      for (int x = 0; x < g.size().x(); ++x) {
        const CellState cell = state(g.cell_centre(x, y, z));
        g.set(x, y, z, cell.clearance, cell.known);
      }
  return g;
}

// A grid around the origin: observed free for x < 4 (the rest never seen), with a wall of
// occupied cells at x in [-6, -5.6].
topics::ClearanceGrid half_seen_grid() {
  return grid_of({60, 60, 40}, {0, 0, 6}, [](const Eigen::Vector3f& c) {
    const float to_wall = std::min(5.0F, std::max({0.0F, -6.0F - c.x(), c.x() + 5.6F}));  // to the slab x in [-6, -5.6]
    return CellState{to_wall, c.x() < 4.0F};
  });
}

TEST(FrontierExplorer, FrontiersAndUnseenSurfacesAreGoalsUntilVisitedSeenOrGivenUp) {
  ExplorationConfig c;
  c.box = Eigen::AlignedBox3f(Eigen::Vector3f(-8, -3, 0), Eigen::Vector3f(8, 3, 8));
  FrontierExplorer explorer(c);
  const topics::ClearanceGrid grid = half_seen_grid();
  const Eigen::Vector3f drone(0, 0, 4);
  explorer.map(grid, drone);
  EXPECT_GT(explorer.frontiers(), 0U);
  EXPECT_GT(explorer.surfaces(), 0U);
  planning::GlobalPath route;
  const planning::UnreachablePoints none;
  const std::size_t goals = explorer.route(drone, none, 1.0F, route);
  ASSERT_GT(goals, 0U);
  bool frontier_goal = false, surface_goal = false;
  for (std::uint32_t i = 0; i < route.count; ++i) {
    const auto& p = route.points[i];
    EXPECT_GE(p.z, c.min_height);
    if (p.x > 2.5F && p.x < 4.0F) frontier_goal = true;                                  // at the seen part's edge
    if (std::abs(p.x - (-5.6F + c.view_distance)) < 1.5F && std::abs(std::cos(p.yaw) + 1) < 0.2F) surface_goal = true;  // facing the wall
  }
  EXPECT_TRUE(frontier_goal);
  EXPECT_TRUE(surface_goal);
  // Every goal is a viewpoint (the local planner may give it up), numbered in route order.
  for (std::uint32_t i = 0; i < route.count; ++i) EXPECT_EQ(route.points[i].viewpoint, std::int32_t(i));

  // A camera at the wall's viewpoint, looking at it: its surface goals are seen.
  perception::CameraView view;
  view.intrinsics.width = 640;
  view.intrinsics.height = 480;
  view.intrinsics.fx = view.intrinsics.fy = 300;
  view.intrinsics.cx = 320;
  view.intrinsics.cy = 240;
  Eigen::Matrix3d camera_axes;  // optical x right, y down, z forward = towards -x (world)
  camera_axes.col(2) = Eigen::Vector3d(-1, 0, 0);
  camera_axes.col(0) = Eigen::Vector3d(0, 1, 0);
  camera_axes.col(1) = camera_axes.col(2).cross(camera_axes.col(0));
  for (float z : {1.0F, 3.0F, 5.0F, 7.0F})
    for (float y : {-2.0F, 0.0F, 2.0F}) {
      view.world_from_camera = Eigen::Isometry3d::Identity();
      view.world_from_camera.linear() = camera_axes;
      view.world_from_camera.translation() = Eigen::Vector3d(-1.0, y, z);
      explorer.see(view);
    }
  planning::GlobalPath after;
  explorer.route(drone, none, 1.0F, after);
  for (std::uint32_t i = 0; i < after.count; ++i)
    EXPECT_FALSE(std::abs(after.points[i].x - (-5.6F + c.view_distance)) < 1.5F && std::abs(std::cos(after.points[i].yaw) + 1) < 0.2F)
        << "a surface goal survived the camera looking at it";

  // Every remaining goal given up: nothing is left.
  planning::UnreachablePoints given_up;
  for (std::uint32_t i = 0; i < after.count && given_up.total < planning::UnreachablePoints::kCapacity; ++i)
    given_up.add(Eigen::Vector3d(after.points[i].x, after.points[i].y, after.points[i].z));
  std::size_t left = explorer.route(drone, given_up, 1.0F, after);
  for (int round = 0; round < 20 && left > 0; ++round) {
    planning::UnreachablePoints more;
    for (std::uint32_t i = 0; i < after.count && more.total < planning::UnreachablePoints::kCapacity; ++i)
      more.add(Eigen::Vector3d(after.points[i].x, after.points[i].y, after.points[i].z));
    left = explorer.route(drone, more, 1.0F, after);
  }
  EXPECT_EQ(left, 0U);
}

// The underside of an overhang, 10 m up: a 2 x 2 m slab (one bin) with observed free space
// below and around it and nothing known above (out of the box there). Its goal is 5 m under
// it, where the gimbal (at most 30 degrees up) never frames it.
topics::ClearanceGrid overhang_grid() {
  return grid_of({60, 60, 50}, {0, 0, 7}, [](const Eigen::Vector3f& c) {
    const bool slab = c.x() > 0 && c.x() < 2 && c.y() > 0 && c.y() < 2 && c.z() > 10;
    return CellState{slab ? 0.0F : 5.0F, c.z() < 10.6F};
  });
}

TEST(FrontierExplorer, ASurfaceTheCameraNeverSeesIsDoneAfterTheDroneDweltAtItsViewpoint) {
  ExplorationConfig c;
  c.box = Eigen::AlignedBox3f(Eigen::Vector3f(-8, -8, 0), Eigen::Vector3f(8, 8, 10.6F));
  FrontierExplorer explorer(c);
  const planning::UnreachablePoints none;
  planning::GlobalPath route;
  // Away from the overhang the goal under it stays, however many cycles pass.
  const Eigen::Vector3f away(6, 6, 4);
  for (int cycle = 0; cycle < 3 * c.dwell_cycles; ++cycle) {
    explorer.map(overhang_grid(), away);
    ASSERT_GT(explorer.route(away, none, 1.0F, route), 0U) << "cycle " << cycle;
  }
  ASSERT_EQ(route.count, 1U);
  const Eigen::Vector3f under(route.points[0].x, route.points[0].y, route.points[0].z);
  EXPECT_LT((under.head<2>() - Eigen::Vector2f(1, 1)).norm(), 0.5F) << "the goal is below the overhang";
  EXPECT_NEAR(under.z(), 10.3F - c.view_distance, 0.5F);
  EXPECT_GT(route.points[0].pitch, 0.4F) << "looking up as far as it may";
  // At it, with no frame ever seeing the surface: done after dwell_cycles, and nothing is left.
  std::size_t left = 1;
  int cycles = 0;
  for (; cycles < 3 * c.dwell_cycles && left > 0; ++cycles) {
    explorer.map(overhang_grid(), under);
    left = explorer.route(under, none, 1.0F, route);
  }
  EXPECT_EQ(left, 0U);
  EXPECT_EQ(cycles, c.dwell_cycles);
}

}  // namespace
}  // namespace flyco::sim_app
