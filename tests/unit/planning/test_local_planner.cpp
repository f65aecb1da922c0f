// SPDX-License-Identifier: Apache-2.0
// One local planning step end to end: horizon, A* round a wall, MINCO through the viewpoints,
// optimised, checked against the hard limits; and the errors that make the caller brake.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "box_world.hpp"
#include "flyco/planning/local_planner.hpp"

namespace flyco::planning {
namespace {

using test::BoxWorld;
std::vector<test::Box> wall(bool door) { return test::wall_with_door(door); }

GlobalPath route() {
  GlobalPath p;
  const GlobalPathPoint points[] = {{3, -1, 2, -0.2F, 0.3F, 0}, {6.5F, 2, 2, -0.3F, 1.2F, 1}, {8, 1.5F, 2.3F, -0.1F, -0.4F, 2}};
  for (const auto& q : points) p.points[p.count++] = q;
  p.cycle = 1;
  return p;
}

LocalState hovering_at_origin() {
  LocalState s;
  s.position = {0, 0, 2};
  return s;
}

TEST(LocalPlanner, FliesThroughTheDoorAndEveryViewpointWithinTheLimits) {
  const BoxWorld world(wall(true));
  LocalPlanner planner;
  const GlobalPath path = route();
  const auto status = planner.plan(hovering_at_origin(), path, 0, world);
  ASSERT_TRUE(status.is_ok()) << status.message();
  const auto& st = planner.stats();
  std::printf("local plan: %zu points (%zu viewpoints, %zu A* legs), %zu iterations (%s), %.2f s, top speed %.3f m/s, "
              "top gimbal rate %.1f deg/s, min clearance %.3f m\n",
              st.points, st.viewpoints, st.astar_legs, st.optimiser.iterations, to_string(st.optimiser.stop),
              planner.trajectory().total_duration(), st.top_speed, st.top_gimbal_rate * 180 / M_PI, st.min_clearance);
  EXPECT_EQ(st.viewpoints, 3U);
  EXPECT_GE(st.astar_legs, 1U);
  const TrajectoryLimits hard;
  EXPECT_LE(st.top_speed, hard.max_speed);
  EXPECT_LE(st.top_gimbal_rate, hard.max_gimbal_rate);
  EXPECT_GE(st.min_clearance, hard.clearance);
  // Each viewpoint is the end of a piece: position within 5 cm and angles within 1 degree (exact
  // by construction).
  const MincoSnap& traj = planner.trajectory();
  std::size_t piece = 0, found = 0;
  for (const auto& p : planner.points()) {
    const MincoSnap::Row end = traj.evaluate(piece, traj.durations()[Eigen::Index(piece)], 0);
    if (p.fixed) {
      const GlobalPathPoint& g = path.points[found++];
      EXPECT_LT((end.head(3) - Eigen::RowVector3d(g.x, g.y, g.z)).norm(), 0.05);
      EXPECT_LT(std::abs(end[3] - g.pitch), M_PI / 180);
      EXPECT_LT(std::abs(std::remainder(end[4] - g.yaw, 2 * M_PI)), M_PI / 180);
    }
    ++piece;
  }
  EXPECT_EQ(found, 3U);
}

TEST(LocalPlanner, WhatCannotBeFlownIsAnErrorThatNamesTheReason) {
  LocalPlanner planner;
  const GlobalPath path = route();
  auto expect = [](const platform::Status& s, const char* words) {
    EXPECT_FALSE(s.is_ok());
    EXPECT_NE(s.message().find(words), std::string::npos) << s.message();
  };
  const BoxWorld closed(wall(false));
  expect(planner.plan(hovering_at_origin(), path, 0, closed), "no free path");
  const BoxWorld open(wall(true));
  LocalState inside = hovering_at_origin();
  inside.position = {4.7, -2, 2};
  expect(planner.plan(inside, path, 0, open), "start");
  LocalState nan = hovering_at_origin();
  nan.velocity.y() = std::numeric_limits<double>::quiet_NaN();
  expect(planner.plan(nan, path, 0, open), "not finite");
  expect(planner.plan(hovering_at_origin(), GlobalPath{}, 0, open), "no path left");
  expect(planner.plan(hovering_at_origin(), path, 3, open), "no path left");
  GlobalPath bad = path;
  bad.points[1].z = std::numeric_limits<float>::infinity();
  expect(planner.plan(hovering_at_origin(), bad, 0, open), "not finite");
  // And a good plan still works afterwards.
  EXPECT_TRUE(planner.plan(hovering_at_origin(), path, 0, open).is_ok());
}

TEST(LocalPlanner, APointItCannotReachYetEndsTheHorizonShortOfIt) {
  // Something seen since the route was planned covers the second viewpoint (or it lies outside
  // the map's window): the plan flies as far towards it as is free, and stops there.
  const BoxWorld world({{{8.0, -1.0, 1.0}, {10.0, 1.0, 3.0}}});
  GlobalPath path;
  path.points[path.count++] = {4, 0, 2, 0, 0, 0};
  path.points[path.count++] = {9, 0, 2, 0, 0, 1};  // inside the box
  path.cycle = 1;
  LocalPlanner planner;
  const auto status = planner.plan(hovering_at_origin(), path, 0, world);
  ASSERT_TRUE(status.is_ok()) << status.message();
  EXPECT_EQ(planner.stats().viewpoints, 1U) << "only the first viewpoint is a fixed point";
  const LocalPathPoint& end = planner.points().back();
  EXPECT_FALSE(end.fixed);
  const Eigen::Vector3d at = end.q.head<3>().transpose();
  EXPECT_GE(world.clearance(at.cast<float>()), AstarOptions{}.safe_radius);
  // The box's face is 1 m from the point and the drone keeps 0.75 m: it stops 1.75-2 m short.
  EXPECT_LT((at - Eigen::Vector3d(9, 0, 2)).norm(), 2.1);
}

TEST(LocalPlanner, ADroneInsideTheClearanceMayFlyAwayButNotCloser) {
  // A wall face at x = 5; the drone hovers 0.7 m from it, inside the 0.85 m clearance the
  // trajectory must keep (a gust, or the wall seen late). Flying away is planned; every plan
  // that kept 0.85 m from its first metre would be refused, and the drone would hover there.
  const BoxWorld world({{{5.0, -5.0, 0.0}, {6.0, 5.0, 5.0}}});
  LocalPlannerConfig config;
  config.limits.clearance = 0.85;
  LocalPlanner planner(config);
  LocalState s;
  s.position = {4.3, 0, 2};
  GlobalPath path;
  path.points[path.count++] = {1, 0, 2, 0, 0, 0};
  path.cycle = 1;
  const auto status = planner.plan(s, path, 0, world);
  ASSERT_TRUE(status.is_ok()) << status.message();
  EXPECT_NEAR(planner.stats().required_clearance, 0.68, 0.03);
  EXPECT_GE(planner.stats().min_clearance, planner.stats().required_clearance);
  // Towards the wall instead: refused, and the message says what was required.
  path.points[0] = {4.6F, 3, 2, 0, 0, 0};
  const auto closer = planner.plan(s, path, 0, world);
  if (!closer.is_ok()) {
    EXPECT_NE(closer.message().find("required"), std::string::npos) << closer.message();
  } else {
    EXPECT_GE(planner.stats().min_clearance, planner.stats().required_clearance) << "a plan that is kept never gets closer";
  }
}

TEST(LocalPlanner, ADroneDriftingTowardsAWallInsideTheClearanceStillGetsAwayFromIt) {
  // As above, 0.65 m from the wall, but the hover drifts towards it (a few cm/s of tracking
  // error). No trajectory can avoid the first centimetres towards the wall: the check allows
  // what the quickest stop needs, and the plan first moves straight out of the clearance.
  const BoxWorld world({{{5.0, -5.0, 0.0}, {6.0, 5.0, 5.0}}});
  LocalPlannerConfig config;
  config.limits.clearance = 0.85;
  config.astar.safe_radius = 1.0F;
  for (const double drift : {0.05, 0.1})
    for (const float goal_x : {1.0F, 4.3F}) {  // away from the wall, and along it
      SCOPED_TRACE(testing::Message() << "drift " << drift << " m/s, goal x " << goal_x);
      LocalPlanner planner(config);
      LocalState s;
      s.position = {4.35, 0, 2};
      s.velocity = {drift, 0, 0};
      GlobalPath path;
      path.points[path.count++] = {goal_x, -6, 2, 0, 0, -1};
      path.cycle = 1;
      const auto status = planner.plan(s, path, 0, world);
      ASSERT_TRUE(status.is_ok()) << status.message();
      EXPECT_EQ(planner.stats().escapes, 1U);
      EXPECT_GE(planner.stats().min_clearance, planner.stats().required_clearance);
      EXPECT_GE(planner.stats().required_clearance, config.drone_radius);
      EXPECT_LT(planner.stats().required_clearance, 0.63) << "more than the tolerance: the stop is allowed for";
      // Where the trajectory ends, it is out of the clearance.
      const MincoSnap& traj = planner.trajectory();
      const std::size_t last = traj.pieces() - 1;
      const Eigen::Vector3d end = traj.evaluate(last, traj.durations()[Eigen::Index(last)], 0).head(3).transpose();
      EXPECT_GE(world.clearance(end.cast<float>()), 0.85F);
    }
  // Too fast towards it: the quickest stop would end within the drone's radius. Refused.
  LocalPlanner planner(config);
  LocalState fast;
  fast.position = {4.35, 0, 2};
  fast.velocity = {0.5, 0, 0};
  GlobalPath path;
  path.points[path.count++] = {1, -6, 2, 0, 0, -1};
  path.cycle = 1;
  const auto status = planner.plan(fast, path, 0, world);
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(status.message().find("required"), std::string::npos) << status.message();
}

TEST(LocalPlanner, WithFreeViewpointsTheHorizonEndsAtTheLastViewpointWithinIt) {
  // The route turns back past the drone: the first viewpoint 4 m ahead, the next 9 m behind
  // it. Cut at the 10 m horizon, the leg back would end 2 m behind the start, and a free
  // viewpoint between the start and that end is pulled onto the straight line between them:
  // the plan would fly backwards and count the viewpoint passed where it never was.
  GlobalPath path;
  path.points[path.count++] = {4, 0, 2, 0, 0, 0};
  path.points[path.count++] = {-5, 0, 2, 0, 0, 1};
  path.cycle = 1;
  const BoxWorld open(std::vector<test::Box>{});
  auto end_of = [](const LocalPlanner& planner) {
    const MincoSnap& traj = planner.trajectory();
    const std::size_t last = traj.pieces() - 1;
    return Eigen::Vector3d(traj.evaluate(last, traj.durations()[Eigen::Index(last)], 0).head(3).transpose());
  };
  LocalPlannerConfig config;
  config.viewpoints_fixed = false;
  LocalPlanner free_planner(config);
  const auto status = free_planner.plan(hovering_at_origin(), path, 0, open);
  ASSERT_TRUE(status.is_ok()) << status.message();
  EXPECT_EQ(free_planner.points().back().source, 0) << "the horizon ends on the first viewpoint";
  EXPECT_LT((end_of(free_planner) - Eigen::Vector3d(4, 0, 2)).norm(), 0.05);
  // With the viewpoints fixed, the first is flown through and the horizon is cut on the leg
  // back, as before.
  LocalPlanner fixed_planner;
  ASSERT_TRUE(fixed_planner.plan(hovering_at_origin(), path, 0, open).is_ok());
  EXPECT_EQ(fixed_planner.stats().viewpoints, 1U);
  EXPECT_EQ(fixed_planner.points().back().source, -1);
  EXPECT_LT((end_of(fixed_planner) - Eigen::Vector3d(-2, 0, 2)).norm(), 0.05);
}

}  // namespace
}  // namespace flyco::planning
