// SPDX-License-Identifier: Apache-2.0
// The 20 Hz local planning stage with an ideal aircraft (it is exactly where the reference
// says): replans keep position, velocity and acceleration continuous, every viewpoint of a
// route longer than the horizon is passed, and the failure rules hold: a failed replan keeps the
// trajectory in use while the map shows it clear beyond the stopping distance, and brakes when
// it does not; a route through a wall, an empty route, a start in an obstacle or a NaN state
// brake with the reason given; a viewpoint no trajectory reaches is given up, listed, and
// passed in later routes too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "box_world.hpp"
#include "flyco/planning/local_planning_stage.hpp"

namespace flyco::planning {
namespace {

using namespace std::chrono_literals;
using test::Box;
using test::BoxWorld;

constexpr platform::Nanos kPeriod = 50ms;

using platform::to_seconds;

GlobalPath make_route(std::initializer_list<GlobalPathPoint> points) {
  GlobalPath p;
  for (const auto& q : points) p.points[p.count++] = q;
  p.cycle = 1;
  return p;
}

// Through the door (x = 4.5..4.9), then on for 25 m: longer than the 10 m horizon.
GlobalPath door_route() {
  return make_route({{3, -1, 2, -0.2F, 0.3F, 0},
                     {6.5F, 2, 2, -0.3F, 1.2F, 1},
                     {8, 1.5F, 2.3F, -0.1F, -0.4F, 2},
                     {12, 0, 2, -0.2F, 0, -1},
                     {16, 2, 2.5F, -0.4F, 0.8F, 3},
                     {20, 0, 2, -0.2F, -0.5F, 4}});
}

LocalState hovering(double x, double y, double z) {
  LocalState s;
  s.position = {x, y, z};
  return s;
}

// Runs the stage at 20 Hz with the aircraft exactly on the reference, from `start`, for at
// most `limit`. `each(now, message)` sees every cycle's published message.
template <class Each>
platform::Nanos fly_ideal(LocalPlanningStage& stage, const GlobalPath& path, const LocalPlannerMap& map, LocalState start,
                          platform::Nanos limit, Each&& each) {
  LocalState now_state = start;
  platform::Nanos now{0};
  for (; now < limit; now += kPeriod) {
    LocalTrajectory in_use;
    const bool had = stage.output().read(in_use) && in_use.mode == TrajectoryMode::kFollow;
    if (had) {
      now_state = state_on(sample_trajectory(in_use, to_seconds(now - in_use.t_start)));
    } else {  // braked or nothing yet: at rest where it is
      now_state.velocity.setZero();
      now_state.acceleration.setZero();
      now_state.jerk.setZero();
      now_state.pitch_rate = now_state.yaw_rate = 0;
      now_state.angle_acceleration.setZero();
      now_state.angle_jerk.setZero();
    }
    (void)stage.run_cycle(now_state, path, map, now);
    LocalTrajectory out;
    EXPECT_TRUE(stage.output().read(out));
    if (!each(now, out, had ? &in_use : nullptr)) break;
  }
  return now;
}

TEST(LocalPlanningStage, FliesARouteLongerThanTheHorizonContinuouslyThroughEveryViewpoint) {
  const BoxWorld world(test::wall_with_door(true));
  LocalPlanningStage stage;
  const GlobalPath path = door_route();
  const TrajectoryLimits hard;
  double worst_jump = 0, top_speed = 0, min_clearance = 1e9;
  std::uint64_t last_sequence = 0;
  std::vector<double> closest(path.count, 1e9);  // reference's closest approach to each point
  fly_ideal(stage, path, world, hovering(0, 0, 2), 120s, [&](platform::Nanos now, const LocalTrajectory& out,
                                                               const LocalTrajectory* before) {
    EXPECT_EQ(out.sequence, last_sequence + 1) << "one message per cycle";
    last_sequence = out.sequence;
    EXPECT_EQ(out.mode, TrajectoryMode::kFollow) << stage.last_error();
    if (before != nullptr && out.t_start == now) {  // a replan: it starts where the old one is now
      const TrajectorySample a = sample_trajectory(*before, to_seconds(now - before->t_start));
      const TrajectorySample b = sample_trajectory(out, 0);
      worst_jump = std::max({worst_jump, (a.position - b.position).norm(), (a.velocity - b.velocity).norm(),
                             (a.acceleration - b.acceleration).norm(), (a.jerk - b.jerk).norm(), std::abs(a.pitch - b.pitch)});
    }
    for (int k = 0; k < 10; ++k) {  // the reference between this cycle and the next
      const TrajectorySample r = sample_trajectory(out, to_seconds(now - out.t_start) + 0.005 * k);
      Eigen::Vector3d g;
      top_speed = std::max(top_speed, r.velocity.norm());
      min_clearance = std::min(min_clearance, world.distance(r.position, g));
      for (std::uint32_t i = 0; i < path.count; ++i)
        closest[i] = std::min(closest[i], (r.position - Eigen::Vector3d(path.points[i].x, path.points[i].y, path.points[i].z)).norm());
    }
    return !stage.stats().route_complete;
  });
  const LocalStageStats& st = stage.stats();
  std::printf("route flown: %llu cycles, %llu plans, %llu failures, max %.2f ms per cycle, worst jump at a replan %.2e\n",
              (unsigned long long)st.cycles, (unsigned long long)st.plans, (unsigned long long)st.failures, st.max_ms, worst_jump);
  EXPECT_TRUE(st.route_complete);
  EXPECT_EQ(st.viewpoints_passed, 5U);
  EXPECT_EQ(st.failures, 0U) << stage.last_error();
  EXPECT_EQ(st.brakes, 0U);
  EXPECT_LT(worst_jump, 1e-6) << "position, velocity and acceleration continuous across replans";
  EXPECT_LE(top_speed, hard.max_speed);
  EXPECT_GE(min_clearance, hard.clearance);
  for (std::uint32_t i = 0; i < path.count; ++i) {
    if (path.points[i].viewpoint >= 0) {
      EXPECT_LT(closest[i], 0.05) << "viewpoint " << i;
    }
  }
  // At the end the reference rests on the last point.
  LocalTrajectory last;
  ASSERT_TRUE(stage.output().read(last));
  const TrajectorySample end = sample_trajectory(last, 1e6);
  EXPECT_TRUE(end.finished);
  EXPECT_LT((end.position - Eigen::Vector3d(20, 0, 2)).norm(), 1e-6);
  EXPECT_EQ(end.velocity.norm(), 0.0);
}

// The camera's position for a body on the reference: the arm turned by the heading.
Eigen::Vector3d camera_at(const TrajectorySample& r, const Eigen::Vector3d& arm) {
  const double c = std::cos(r.heading), s = std::sin(r.heading);
  return r.position + Eigen::Vector3d(c * arm.x() - s * arm.y(), s * arm.x() + c * arm.y(), arm.z());
}

TEST(CameraLeverArm, MovesEachViewpointByTheArmTurnedToItsHeadingAndLeavesWaypoints) {
  const GlobalPath route = make_route({{1, 2, 3, -0.3F, float(M_PI / 2), 0}, {4, 5, 6, 0, 0, -1}, {7, 8, 9, 0.1F, 0, 1}});
  GlobalPath body;
  move_viewpoints_to_body(route, {0.15, 0, 0.25}, body);
  ASSERT_EQ(body.count, 3U);
  EXPECT_EQ(body.cycle, route.cycle);
  // Heading north: forward is +y.
  EXPECT_NEAR(body.points[0].x, 1.0F, 1e-6F);
  EXPECT_NEAR(body.points[0].y, 1.85F, 1e-6F);
  EXPECT_NEAR(body.points[0].z, 2.75F, 1e-6F);
  EXPECT_EQ(body.points[0].pitch, route.points[0].pitch);
  EXPECT_EQ(body.points[0].yaw, route.points[0].yaw);
  EXPECT_EQ(body.points[0].viewpoint, 0);
  // A waypoint is a place for the body already.
  EXPECT_EQ(body.points[1].x, 4.0F);
  EXPECT_EQ(body.points[1].y, 5.0F);
  EXPECT_EQ(body.points[1].z, 6.0F);
  // Heading east: forward is +x.
  EXPECT_NEAR(body.points[2].x, 6.85F, 1e-6F);
  EXPECT_NEAR(body.points[2].y, 8.0F, 1e-6F);
  EXPECT_NEAR(body.points[2].z, 8.75F, 1e-6F);
}

// With the gimbal a lever arm from the body origin, the body flies to where the camera is at each
// viewpoint.
TEST(LocalPlanningStage, WithACameraLeverArmTheCameraPassesThroughEveryViewpoint) {
  const BoxWorld world(test::wall_with_door(true));
  LocalStageConfig config;
  config.camera_in_body = {0.15, 0, 0.25};
  LocalPlanningStage stage(config);
  const GlobalPath path = door_route();
  std::vector<double> camera_closest(path.count, 1e9), body_closest(path.count, 1e9);
  fly_ideal(stage, path, world, hovering(0, 0, 2), 120s, [&](platform::Nanos now, const LocalTrajectory& out, const LocalTrajectory*) {
    EXPECT_EQ(out.mode, TrajectoryMode::kFollow) << stage.last_error();
    for (int k = 0; k < 10; ++k) {
      const TrajectorySample r = sample_trajectory(out, to_seconds(now - out.t_start) + 0.005 * k);
      const Eigen::Vector3d camera = camera_at(r, config.camera_in_body);
      for (std::uint32_t i = 0; i < path.count; ++i) {
        const Eigen::Vector3d q(path.points[i].x, path.points[i].y, path.points[i].z);
        camera_closest[i] = std::min(camera_closest[i], (camera - q).norm());
        body_closest[i] = std::min(body_closest[i], (r.position - q).norm());
      }
    }
    return !stage.stats().route_complete;
  });
  EXPECT_TRUE(stage.stats().route_complete);
  EXPECT_EQ(stage.stats().viewpoints_passed, 5U);
  for (std::uint32_t i = 0; i < path.count; ++i) {
    if (path.points[i].viewpoint < 0) continue;  // a free point of the optimisation, with or without the arm
    EXPECT_LT(camera_closest[i], 0.05) << "viewpoint " << i;
    EXPECT_GT(body_closest[i], 0.2) << "viewpoint " << i << ": the body stays an arm's length off it";
  }
}

TEST(LocalPlanningStage, EachPlanRecordsItsLengthDurationViewpointsAndBindingLimit) {
  const BoxWorld world(test::wall_with_door(true));
  LocalPlanningStage stage;
  const GlobalPath path = door_route();
  const TrajectoryLimits hard;
  ASSERT_TRUE(stage.run_cycle(hovering(0, 0, 2), path, world, platform::Nanos{0}).is_ok()) << stage.last_error();
  const LocalStageStats& st = stage.stats();
  // From (0, 0, 2) the horizon holds the first viewpoints: at least the straight line to the
  // first, at most the horizon with A* corners.
  EXPECT_GE(st.plan_metres, std::hypot(3.0, 1.0));
  EXPECT_LE(st.plan_metres, 1.5 * LocalPlannerConfig{}.horizon);
  EXPECT_GT(st.plan_seconds, 0);
  EXPECT_LE(st.plan_metres / st.plan_seconds, hard.max_speed) << "its average speed keeps the limit";
  EXPECT_GE(st.plan_viewpoints, 1U);
  EXPECT_GT(st.plan_time_ratio, 0);
  EXPECT_LE(st.plan_time_ratio, 1);
  const std::string binding = st.plan_binding;
  EXPECT_TRUE(binding == "speed" || binding == "gimbal rate" || binding == "acceleration" || binding == "jerk") << binding;
}

// An open straight route with its points 8 m apart, flown by an ideal aircraft: the median
// speed, and the time from the start to the route's end.
std::pair<double, double> fly_open_route_with_long_legs(double max_piece_length) {
  const BoxWorld world;
  LocalStageConfig config;
  config.planner.max_piece_length = max_piece_length;
  LocalPlanningStage stage(config);
  GlobalPath path;
  for (int i = 1; i <= 5; ++i) path.points[path.count++] = {float(8 * i), 0, 3, 0, 0, i - 1};
  path.cycle = 1;
  std::vector<double> speeds;
  const platform::Nanos end = fly_ideal(stage, path, world, hovering(0, 0, 3), 120s, [&](platform::Nanos now, const LocalTrajectory& out, const LocalTrajectory*) {
    speeds.push_back(sample_trajectory(out, to_seconds(now - out.t_start)).velocity.norm());
    return !stage.stats().route_complete;
  });
  std::sort(speeds.begin(), speeds.end());
  return {speeds[speeds.size() / 2], to_seconds(end)};
}

TEST(LocalPlanningStage, LongLegsAreSplitSoTheDroneCruisesNearTheSpeedLimit) {
  // One polynomial piece per 8 m leg cannot both cruise and slow to the rest the 10 m horizon
  // ends in: every plan sags in the middle, and the drone flies well under the limit.
  const auto [split_speed, split_time] = fly_open_route_with_long_legs(LocalPlannerConfig{}.max_piece_length);
  const auto [whole_speed, whole_time] = fly_open_route_with_long_legs(0.0);
  std::printf("40 m, points 8 m apart: split %.2f m/s median, %.1f s; unsplit %.2f m/s, %.1f s\n", split_speed, split_time, whole_speed,
              whole_time);
  EXPECT_GE(split_speed, 0.85) << "the limit is 1 m/s, the optimiser aims at 95 % of it";
  EXPECT_LT(split_time, whole_time);
}

TEST(LocalPlanningStage, AFailedReplanKeepsTheTrajectoryUntilTheObstacleIsWithinStoppingDistance) {
  BoxWorld world;
  LocalPlanningStage stage;
  const GlobalPath path = make_route({{4, 0, 2, -0.2F, 0, 0}, {8, 0, 2, -0.2F, 0, 1}, {12, 0, 2, -0.2F, 0, 2},
                                      {16, 0, 2, -0.2F, 0, 3}, {20, 0, 2, -0.2F, 0, 4}});
  bool wall_added = false;
  double braked_at = -1, speed_at_brake = 0;
  std::uint64_t kept_before_brake = 0;
  fly_ideal(stage, path, world, hovering(0, 0, 2), 60s, [&](platform::Nanos now, const LocalTrajectory& out, const LocalTrajectory* before) {
    if (!wall_added && stage.stats().next_point >= 1) {
      // A wall nobody predicted, with no way round, 6 m ahead: no replan can succeed.
      world.add({{10, -30, -5}, {10.4, 30, 30}});
      wall_added = true;
    }
    if (out.mode != TrajectoryMode::kBrake) return true;
    kept_before_brake = stage.stats().kept;
    if (before != nullptr) {
      const TrajectorySample r = sample_trajectory(*before, to_seconds(now - before->t_start));
      braked_at = r.position.x();
      speed_at_brake = r.velocity.norm();
    }
    return false;
  });
  ASSERT_TRUE(wall_added);
  const LocalStageStats& st = stage.stats();
  EXPECT_TRUE(st.braking);
  EXPECT_EQ(st.brakes, 1U);
  EXPECT_GT(kept_before_brake, 20U) << "the trajectory in use was flown on while the wall was far";
  EXPECT_NE(stage.last_error().find("no free path"), std::string::npos) << stage.last_error();
  // The drone's edge touches the wall at x = 10 - 0.55. It braked with at least the stopping
  // distance left (reaction 0.25 s plus a cycle, then 1 m/s^2), and not much more: the
  // trajectory in use was flown until then.
  const LocalStageConfig config;
  const double v = speed_at_brake;
  const double stopping = v * (config.reaction_time + 0.05) + v * v / (2 * config.brake_deceleration);
  std::printf("braked at x = %.2f m at %.2f m/s, %.2f m before the drone would touch the wall (stopping distance %.2f m)\n",
              braked_at, v, 9.45 - braked_at, stopping);
  EXPECT_GT(v, 0.5);
  EXPECT_GE(9.45 - braked_at, stopping);
  EXPECT_LE(9.45 - braked_at, stopping + 0.15);
}

TEST(LocalPlanningStage, WhatCannotBeFlownBrakesWithTheReason) {
  auto first_cycle = [](const GlobalPath& path, const LocalPlannerMap& map, const LocalState& s, const char* words) {
    LocalPlanningStage stage;
    const platform::Status status = stage.run_cycle(s, path, map, 0ns);
    EXPECT_FALSE(status.is_ok());
    EXPECT_NE(status.message().find(words), std::string::npos) << status.message();
    LocalTrajectory out;
    ASSERT_TRUE(stage.output().read(out));
    EXPECT_EQ(out.mode, TrajectoryMode::kBrake);
    EXPECT_TRUE(stage.stats().braking);
    EXPECT_EQ(stage.stats().route_empty, path.count == 0) << "an empty route is told apart from a failed plan";
  };
  const BoxWorld closed(test::wall_with_door(false)), open(test::wall_with_door(true));
  first_cycle(door_route(), closed, hovering(0, 0, 2), "no free path");
  first_cycle(GlobalPath{}, open, hovering(0, 0, 2), "no route");
  first_cycle(door_route(), open, hovering(4.7, -2, 2), "start");
  LocalState nan = hovering(0, 0, 2);
  nan.position.x() = std::numeric_limits<double>::quiet_NaN();
  first_cycle(door_route(), open, nan, "not finite");
}

TEST(LocalPlanningStage, ANonFiniteStateWhileFlyingBrakesInsteadOfKeepingTheTrajectory) {
  const BoxWorld open(test::wall_with_door(true));
  LocalPlanningStage stage;
  const GlobalPath path = door_route();
  ASSERT_TRUE(stage.run_cycle(hovering(0, 0, 2), path, open, 0ns).is_ok());
  LocalState nan = hovering(0.1, 0, 2);
  nan.velocity.z() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(stage.run_cycle(nan, path, open, kPeriod).is_ok());
  LocalTrajectory out;
  ASSERT_TRUE(stage.output().read(out));
  EXPECT_EQ(out.mode, TrajectoryMode::kBrake);
  // The next good state resumes the route.
  EXPECT_TRUE(stage.run_cycle(hovering(0.1, 0, 2), path, open, 2 * kPeriod).is_ok());
  ASSERT_TRUE(stage.output().read(out));
  EXPECT_EQ(out.mode, TrajectoryMode::kFollow);
  EXPECT_FALSE(stage.stats().braking);
}

TEST(LocalPlanningStage, ANewRouteStartsItsProgressAgain) {
  const BoxWorld open;
  LocalPlanningStage stage;
  GlobalPath path = make_route({{2, 0, 2, 0, 0, 0}, {4, 0, 2, 0, 0, 1}});
  fly_ideal(stage, path, open, hovering(0, 0, 2), 30s,
            [&](platform::Nanos, const LocalTrajectory&, const LocalTrajectory*) { return !stage.stats().route_complete; });
  EXPECT_EQ(stage.stats().next_point, 2U);
  path = make_route({{4, 2, 2, 0, 0, 0}, {2, 2, 2, 0, 0, 1}, {0, 2, 2, 0, 0, 2}});
  path.cycle = 2;
  ASSERT_TRUE(stage.run_cycle(hovering(4, 0, 2), path, open, 40s).is_ok());
  EXPECT_EQ(stage.stats().next_point, 0U);
  EXPECT_FALSE(stage.stats().route_complete);
}

TEST(LocalPlanningStage, EveryViewpointFlownThroughCountsOnceWhileNewRoutesKeepComing) {
  // As the global planner does: a new route every second (here what is left of the last one),
  // most of them before the drone reaches the next viewpoint. Each viewpoint flown through
  // counts once, whichever route the trajectory that passed it was planned on.
  const BoxWorld world(test::wall_with_door(true));
  LocalPlanningStage stage;
  GlobalPath path = door_route();
  platform::Nanos next_route = 1s;
  int routes = 1;
  fly_ideal(stage, path, world, hovering(0, 0, 2), 180s, [&](platform::Nanos now, const LocalTrajectory&, const LocalTrajectory*) {
    if (stage.stats().route_complete) return false;
    if (now >= next_route) {
      next_route += 1s;
      GlobalPath rest;
      for (std::uint32_t i = stage.stats().next_point; i < path.count; ++i) rest.points[rest.count++] = path.points[i];
      rest.cycle = path.cycle + 1;
      if (rest.count > 0) {
        path = rest;
        ++routes;
      }
    }
    return true;
  });
  EXPECT_TRUE(stage.stats().route_complete);
  EXPECT_GT(routes, 10) << "the routes changed under the drone all along";
  EXPECT_EQ(stage.stats().viewpoints_passed, 5U);
}

// A viewpoint inside a block (the prediction put it inside the real structure): the stage
// brakes in front of it, gives it up after give_up_after, flies on to the next one, and a
// later route with the same place in it is flown without stopping there again.
TEST(LocalPlanningStage, AViewpointNoTrajectoryReachesIsGivenUpAndTheRouteFlownOn) {
  const BoxWorld world({{{5, -1, 0}, {7, 1, 4}}});
  LocalPlanningStage stage;
  const GlobalPath path = make_route({{3, 0, 2, 0, 0, 0}, {6, 0, 2, 0, 0, 1}, {6, 4, 2, 0, 0, 2}});
  platform::Nanos braking_for{0};
  const platform::Nanos end = fly_ideal(stage, path, world, hovering(0, 0, 2), 60s, [&](platform::Nanos, const LocalTrajectory& out, const LocalTrajectory*) {
    if (out.mode == TrajectoryMode::kBrake) braking_for += kPeriod;
    return !stage.stats().route_complete;
  });
  EXPECT_LT(end, 60s);
  EXPECT_TRUE(stage.stats().route_complete);
  EXPECT_EQ(stage.stats().viewpoints_passed, 2U);  // the first and the last
  ASSERT_EQ(stage.stats().unreachable.total, 1U);
  EXPECT_LT((stage.stats().unreachable.at(0) - Eigen::Vector3f(6, 0, 2)).norm(), 1e-4F);
  // It hovered about give_up_after, not until the mission's planner failsafe (5 s).
  EXPECT_LE(to_seconds(braking_for), 2 * 1.5);

  // The next route still has a viewpoint 0.5 m from the given-up place: passed at once.
  GlobalPath again = make_route({{6, 2, 2, 0, 0, 0}, {6.5F, 0, 2, 0, 0, 1}, {3, 0, 2, 0, 0, 2}});
  again.cycle = 2;
  braking_for = platform::Nanos{0};
  LocalTrajectory last;
  ASSERT_TRUE(stage.output().read(last));
  const LocalState at_end = state_on(sample_trajectory(last, 1e3));
  fly_ideal(stage, again, world, at_end, 60s, [&](platform::Nanos, const LocalTrajectory& out, const LocalTrajectory*) {
    if (out.mode == TrajectoryMode::kBrake) braking_for += kPeriod;
    return !stage.stats().route_complete;
  });
  EXPECT_TRUE(stage.stats().route_complete);
  EXPECT_EQ(braking_for.count(), 0);
  EXPECT_EQ(stage.stats().unreachable.total, 1U);
}

// The way home is never given up: a route of waypoints only brakes for as long as it fails.
TEST(LocalPlanningStage, WaypointsThatCannotBeReachedAreNotGivenUp) {
  const BoxWorld world({{{5, -1, 0}, {7, 1, 4}}});
  LocalPlanningStage stage;
  const GlobalPath path = make_route({{6, 0, 2, 0, 0, -1}});
  fly_ideal(stage, path, world, hovering(3, 0, 2), 5s, [](platform::Nanos, const LocalTrajectory&, const LocalTrajectory*) { return true; });
  EXPECT_TRUE(stage.stats().braking);
  EXPECT_EQ(stage.stats().unreachable.total, 0U);
}

}  // namespace
}  // namespace flyco::planning

