// SPDX-License-Identifier: Apache-2.0
// One global planning cycle and the next (paper, Algorithm 2) on small closed solids: the
// viewpoints cover what can be seen, every one is outside and clear of the mesh, the route visits
// each once, consistency keeps the next cycle's route, and bad meshes are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <algorithm>
#include <chrono>
#include <set>

#include "flyco/planning/global_planner.hpp"
#include "flyco/planning/global_planning_stage.hpp"
#include "flyco/planning/trajectory_cost.hpp"
#include "route_consistency.hpp"
#include "small_planner_config.hpp"
#include "voxel_solids.hpp"

namespace flyco::planning {
namespace {

GlobalPlannerConfig small_config() { return test::small_planner_config(); }

PlannerInput input_for(const SurfaceMesh& mesh) {
  PlannerInput in;
  in.mesh = &mesh;
  in.drone.position = {0, -12, 2};
  return in;
}

TEST(GlobalPlanner, CoversAUShapeFromOutsideWithOneVisitEach) {
  const SurfaceMesh u = test::u_block();
  GlobalPlanner planner(small_config());
  GlobalPlan plan;
  ASSERT_TRUE(planner.plan(input_for(u), plan).is_ok());
  ASSERT_FALSE(plan.viewpoints.empty());
  // Nearly everything open is coverable (the floor it stands on is not a target), and the
  // chosen set covers all of that.
  EXPECT_GT(double(plan.stats.coverable), 0.95 * double(plan.stats.targets));
  TriangleBvh bvh;
  bvh.build(u);
  for (const Viewpoint& vp : plan.viewpoints) {
    EXPECT_LT(winding_number(u, vp.position), 0.5) << "inside: " << vp.position.transpose();
    EXPECT_GE(bvh.closest(vp.position, 10).distance, small_config().viewpoints.safe_distance - 1e-4F);
    EXPECT_GE(vp.position.z(), small_config().viewpoints.min_height);
    EXPECT_GE(vp.pitch, small_config().camera.pitch_min);
    EXPECT_LE(vp.pitch, small_config().camera.pitch_max);
  }
  // The route: every viewpoint exactly once, groups partition them.
  std::set<std::uint32_t> visited(plan.route.order.begin(), plan.route.order.end());
  EXPECT_EQ(visited.size(), plan.viewpoints.size());
  EXPECT_EQ(plan.route.order.size(), plan.viewpoints.size());
  std::size_t members = 0;
  for (const auto& g : plan.route.groups) members += g.members.size();
  EXPECT_EQ(members, plan.viewpoints.size());
  EXPECT_EQ(plan.route.group_sequence.size(), plan.route.groups.size());
  // Every leg of the path between consecutive waypoints is clear of the mesh (detours through
  // the roadmap where the straight leg is not).
  Eigen::Vector3f at = input_for(u).drone.position;
  for (const auto& w : plan.route.path) {
    EXPECT_FALSE(bvh.segment_blocked(at, w.pose.position)) << at.transpose() << " -> " << w.pose.position.transpose();
    at = w.pose.position;
  }
  EXPECT_GT(plan.route.length, 0);
}

TEST(GlobalPlanner, AFullyObservedSurfaceNeedsNoViewpoints) {
  struct All final : ObservedSurface {
    bool observed(const Eigen::Vector3f&, const Eigen::Vector3f&) const override { return true; }
  } all;
  const SurfaceMesh box = test::box_block(4, 4, 4);
  GlobalPlanner planner(small_config());
  PlannerInput in = input_for(box);
  in.observed = &all;
  GlobalPlan plan;
  ASSERT_TRUE(planner.plan(in, plan).is_ok());
  EXPECT_TRUE(plan.viewpoints.empty());
  EXPECT_TRUE(plan.route.path.empty());
}

TEST(GlobalPlanner, ObstaclesKeepViewpointsAway) {
  // A wall of obstacle (say a row of trees) 2.5 m in front of the box's -y face.
  struct Wall final : ObstacleField {
    float clearance(const Eigen::Vector3f& p) const override { return std::abs(p.y() + 4.5F); }
  } wall;
  const SurfaceMesh box = test::box_block(4, 4, 4);
  GlobalPlanner planner(small_config());
  PlannerInput in = input_for(box);
  in.obstacles = &wall;
  GlobalPlan plan;
  ASSERT_TRUE(planner.plan(in, plan).is_ok());
  for (const Viewpoint& vp : plan.viewpoints) EXPECT_GE(wall.clearance(vp.position), 1.0F) << vp.position.transpose();
}

TEST(GlobalPlanner, NoViewpointWhereNoWayLeadsNotEvenOneCarriedOver) {
  // Everything beyond y = 1 is cut off from the drone (say the space behind a fence it cannot
  // pass); the box's +y face can be seen from nowhere else at the viewing distance.
  struct CutOff final : ObstacleField {
    bool cut = true;
    float clearance(const Eigen::Vector3f&) const override { return 10.0F; }
    bool reachable(const Eigen::Vector3f& p) const override { return !cut || p.y() < 1.0F; }
  } field;
  const SurfaceMesh box = test::box_block(4, 4, 4);
  GlobalPlanner open_planner(small_config());
  PlannerInput in = input_for(box);
  in.obstacles = &field;
  field.cut = false;
  GlobalPlan all;
  ASSERT_TRUE(open_planner.plan(in, all).is_ok());
  EXPECT_EQ(all.stats.unreachable, 0U);
  ASSERT_TRUE(std::any_of(all.viewpoints.begin(), all.viewpoints.end(), [](const Viewpoint& vp) { return vp.position.y() >= 1.0F; }));

  field.cut = true;
  GlobalPlanner planner(small_config());
  GlobalPlan plan;
  ASSERT_TRUE(planner.plan(in, plan).is_ok());
  ASSERT_FALSE(plan.viewpoints.empty());
  for (const Viewpoint& vp : plan.viewpoints) EXPECT_LT(vp.position.y(), 1.0F) << vp.position.transpose();
  EXPECT_GT(plan.stats.unreachable, 0U);
  EXPECT_LT(plan.stats.coverable, all.stats.coverable) << "the +y face's targets are not coverable";
  // Cut off after a cycle with the whole way open: the carried-over viewpoints beyond go too.
  field.cut = false;
  ASSERT_TRUE(planner.plan(in, plan).is_ok());
  field.cut = true;
  ASSERT_TRUE(planner.plan(in, plan).is_ok());
  for (const Viewpoint& vp : plan.viewpoints) EXPECT_LT(vp.position.y(), 1.0F) << vp.position.transpose();
}

// The route's cost model orders viewpoints by the time the local planner will take between them;
// with other limits it weighs a turn of the camera wrongly against travel.
TEST(GlobalPlanner, TheRouteCostModelUsesTheLimitsTheLocalPlannerFliesBy) {
  const RouteOptions route;
  const TrajectoryLimits flown;
  EXPECT_FLOAT_EQ(route.max_speed, float(flown.max_speed));
  EXPECT_FLOAT_EQ(route.yaw_rate, float(flown.max_gimbal_rate));
  EXPECT_FLOAT_EQ(route.pitch_rate, float(flown.max_gimbal_rate));
}

TEST(GlobalPlanner, DegenerateMeshesGetAClearErrorAndNoRoute) {
  GlobalPlanner planner(small_config());
  GlobalPlan plan;
  auto expect_refused = [&](const SurfaceMesh& mesh, const std::string& words) {
    const auto status = planner.plan(input_for(mesh), plan);
    EXPECT_FALSE(status.is_ok());
    EXPECT_NE(status.message().find(words), std::string::npos) << status.message();
    EXPECT_TRUE(plan.viewpoints.empty());
    EXPECT_TRUE(plan.route.path.empty());
  };
  expect_refused(SurfaceMesh{}, "empty");
  SurfaceMesh open = test::box_block(4, 4, 4);
  open.triangles.pop_back();
  expect_refused(open, "not closed");
  SurfaceMesh nan = test::box_block(4, 4, 4);
  nan.vertices[3].x() = std::numeric_limits<float>::quiet_NaN();
  expect_refused(nan, "not finite");
  // Two boxes sharing one edge's triangles three times over: a fin glued onto a box edge.
  SurfaceMesh fin = test::box_block(4, 4, 4);
  const std::uint32_t a = fin.triangles[0][0], b = fin.triangles[0][1];
  fin.vertices.emplace_back(0, 0, 9);
  fin.triangles.push_back({a, b, std::uint32_t(fin.vertices.size() - 1)});
  fin.triangles.push_back({b, a, std::uint32_t(fin.vertices.size() - 1)});
  expect_refused(fin, "manifold");
  SurfaceMesh out_of_range = test::box_block(4, 4, 4);
  out_of_range.triangles[2][1] = 9999;
  expect_refused(out_of_range, "uses vertex 9999");
  // A NaN drone pose is refused too, before any work.
  const SurfaceMesh box = test::box_block(4, 4, 4);
  PlannerInput in = input_for(box);
  in.drone.position.z() = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(planner.plan(in, plan).is_ok());
  // And after all that, a good mesh still plans.
  EXPECT_TRUE(planner.plan(input_for(box), plan).is_ok());
  EXPECT_FALSE(plan.viewpoints.empty());
}

struct TwoCycles {
  GlobalPlan first, second;
};

TwoCycles plan_twice(bool consistency) {
  GlobalPlannerConfig config = small_config();
  config.consistency = consistency;
  GlobalPlanner planner(config);
  const SurfaceMesh u = test::u_block();
  const SurfaceMesh u2 = test::nudged(u, 1);
  TwoCycles out;
  EXPECT_TRUE(planner.plan(input_for(u), out.first).is_ok());
  EXPECT_TRUE(planner.plan(input_for(u2), out.second).is_ok());
  return out;
}

TEST(GlobalPlannerConsistency, ARefinedMeshKeepsViewpointsAndFirstGroupsWithConsistencyOn) {
  const TwoCycles on = plan_twice(true);
  EXPECT_GT(on.second.stats.reused, on.second.viewpoints.size() / 2) << "reused " << on.second.stats.reused;
  EXPECT_GT(test::kept_share(on.first, on.second), 0.5);
  EXPECT_EQ(on.second.stats.matched, 2U);
  EXPECT_GT(test::first_groups_kept(on.first, on.second, 2), 0.7);
}

TEST(GlobalPlannerConsistency, WithConsistencyOffTheSameRefinementReshuffles) {
  const TwoCycles on = plan_twice(true);
  const TwoCycles off = plan_twice(false);
  std::printf("consistency on: %zu of %zu viewpoints reused, %.0f%% kept, first two groups %.0f%% kept; "
              "off: %.0f%% kept, first two groups %.0f%% kept\n",
              on.second.stats.reused, on.second.viewpoints.size(), 100 * test::kept_share(on.first, on.second),
              100 * test::first_groups_kept(on.first, on.second, 2), 100 * test::kept_share(off.first, off.second),
              100 * test::first_groups_kept(off.first, off.second, 2));
  EXPECT_EQ(off.second.stats.reused, 0U);
  EXPECT_EQ(off.second.stats.matched, 0U);
  // Planned from scratch, the 4 cm refinement moves the viewpoints (every candidate and merge
  // shifts) and with them the groups.
  EXPECT_LT(test::kept_share(off.first, off.second), 0.5 * test::kept_share(on.first, on.second));
  EXPECT_LT(test::first_groups_kept(off.first, off.second, 2), 0.5 * test::first_groups_kept(on.first, on.second, 2));
}

// The viewpoint the drone is flying to stays the route's first while it has something left to
// see, even when the drone has drifted nearer another one and the mesh was refined.
TEST(GlobalPlannerConsistency, TheViewpointTheDroneFliesToStaysFirst) {
  for (const bool consistency : {true, false}) {
    GlobalPlannerConfig config = small_config();
    config.consistency = consistency;
    config.viewpoints.min_new_targets = 1;  // the set this scene's drone positions were chosen for
    GlobalPlanner planner(config);
    const SurfaceMesh u = test::u_block();
    const SurfaceMesh u2 = test::nudged(u, 1);
    GlobalPlan first, second;
    ASSERT_TRUE(planner.plan(input_for(u), first).is_ok());
    ASSERT_GE(first.route.order.size(), 4U);
    const Eigen::Vector3f lead = first.viewpoints[first.route.order.front()].position;
    // The drone is now a fifth of the way from the third viewpoint of the route to the lead: the
    // third is far nearer, so a route planned afresh from here starts elsewhere.
    const Eigen::Vector3f third = first.viewpoints[first.route.order[2]].position;
    PlannerInput in = input_for(u2);
    in.drone.position = third + 0.2F * (lead - third);
    ASSERT_TRUE(planner.plan(in, second).is_ok());
    ASSERT_FALSE(second.route.order.empty());
    const Eigen::Vector3f now_first = second.viewpoints[second.route.order.front()].position;
    if (consistency) {
      EXPECT_EQ(second.stats.lead, LeadOutcome::kKept);
      EXPECT_LT((now_first - lead).norm(), 1e-4F) << "the lead moved to " << now_first.transpose();
    } else {
      EXPECT_EQ(second.stats.lead, LeadOutcome::kNoLead);
      EXPECT_GT((now_first - lead).norm(), 0.5F) << "planned afresh, the route starts nearer the drone";
    }
  }
}

// A drone at its lead has reached it: the next route is planned as Eq. 11 alone has it, even
// when the camera missed what the lead was to see.
TEST(GlobalPlannerConsistency, AReachedLeadIsReleased) {
  GlobalPlanner planner(small_config());
  const SurfaceMesh u = test::u_block();
  GlobalPlan first, second;
  ASSERT_TRUE(planner.plan(input_for(u), first).is_ok());
  ASSERT_FALSE(first.route.order.empty());
  const SurfaceMesh u2 = test::nudged(u, 1);
  PlannerInput in = input_for(u2);
  in.drone.position = first.viewpoints[first.route.order.front()].position + Eigen::Vector3f(0.5F, 0, 0);
  ASSERT_TRUE(planner.plan(in, second).is_ok());
  EXPECT_EQ(second.stats.lead, LeadOutcome::kReached);
}

// The surface the first plan's first group was chosen to cover, as seen: what the camera has
// after the drone flew that group.
struct FirstGroupFlown final : ObservedSurface {
  std::vector<Eigen::Vector3f> seen;
  FirstGroupFlown(const GlobalPlan& plan, const GlobalPlanner& planner) {
    const ViewpointGroup& g = plan.route.groups[plan.route.group_sequence.front()];
    for (std::uint32_t v : g.members)
      for (const Eigen::Vector3f& p : planner.last_covered()[v]) seen.push_back(p);
  }
  bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f&) const override {
    return std::any_of(seen.begin(), seen.end(), [&](const Eigen::Vector3f& q) { return (p - q).norm() < 0.5F; });
  }
};

// Eq. 12 matches the last sequence's groups to this cycle's by chamfer distance. Once the first
// group is flown its viewpoints are gone, and the nearest group left is a neighbour: within
// R_g it was taken for the flown one and held first (fire station: the drone went on to the
// next few viewpoints near it for a minute while the matched second group, 20 m off, waited).
// With a match radius below the neighbours' distance (the default, 2 m, against 8 m R_g) the
// matching ends there and the ATSP orders the route afresh from the drone.
TEST(GlobalPlannerConsistency, AFlownFirstGroupIsNotMatchedToItsNeighbourWithinTheMatchRadius) {
  for (const float radius : {5.0F, 1.0F}) {  // R_g here (small_planner_config), and below it
    GlobalPlannerConfig config = small_config();
    config.match_radius = radius;
    GlobalPlanner planner(config);
    const SurfaceMesh u = test::u_block();
    GlobalPlan first, second;
    ASSERT_TRUE(planner.plan(input_for(u), first).is_ok());
    ASSERT_GE(first.route.group_sequence.size(), 3U);
    const FirstGroupFlown flown(first, planner);
    const ViewpointGroup& g = first.route.groups[first.route.group_sequence.front()];
    PlannerInput in = input_for(u);
    in.observed = &flown;
    in.drone.position = first.viewpoints[g.members.back()].position;
    ASSERT_TRUE(planner.plan(in, second).is_ok());
    for (std::uint32_t v : g.members)
      for (const Viewpoint& now : second.viewpoints)
        EXPECT_GT((now.position - first.viewpoints[v].position).norm(), 1e-3F) << "a flown viewpoint is still planned";
    if (radius == 5.0F) {
      EXPECT_GE(second.stats.matched, 1U) << "with R_g (5 m here) a neighbour stands in for the flown group";
    } else {
      EXPECT_EQ(second.stats.matched, 0U);
      EXPECT_EQ(second.route.fixed_groups, 0U);
    }
  }
}

// A lead the local planner has flown past is released however far off the drone went by it
// (viewpoints as free waypoints), and held while it has not.
TEST(GlobalPlannerConsistency, ALeadFlownPastIsReleasedFarFromIt) {
  const SurfaceMesh u = test::u_block();
  const SurfaceMesh u2 = test::nudged(u, 1);
  for (const bool passed : {false, true}) {
    GlobalPlanner planner(small_config());
    GlobalPlan first, second;
    ASSERT_TRUE(planner.plan(input_for(u), first).is_ok());
    ASSERT_FALSE(first.route.order.empty());
    PlannerInput in = input_for(u2);
    in.drone.position = first.viewpoints[first.route.order.front()].position + Eigen::Vector3f(0, 0, 3.0F);  // 3 m over it
    in.lead_passed = passed;
    ASSERT_TRUE(planner.plan(in, second).is_ok());
    EXPECT_EQ(second.stats.lead, passed ? LeadOutcome::kReached : LeadOutcome::kKept) << "passed " << passed;
  }
}

// Once everything the lead saw is observed it is dropped like any other viewpoint.
TEST(GlobalPlannerConsistency, AnObservedLeadIsDropped) {
  struct All final : ObservedSurface {
    bool observed(const Eigen::Vector3f&, const Eigen::Vector3f&) const override { return true; }
  } all;
  GlobalPlanner planner(small_config());
  const SurfaceMesh box = test::box_block(4, 4, 4);
  GlobalPlan plan;
  ASSERT_TRUE(planner.plan(input_for(box), plan).is_ok());
  EXPECT_EQ(plan.stats.lead, LeadOutcome::kNoLead) << "no last route";
  PlannerInput in = input_for(box);
  in.observed = &all;
  ASSERT_TRUE(planner.plan(in, plan).is_ok());
  EXPECT_EQ(plan.stats.lead, LeadOutcome::kNothingLeft);
  EXPECT_TRUE(plan.route.order.empty());
}

// A viewpoint costs the flight to it whatever it sees: a patch of one or two open targets gets
// none, a patch of a few square metres does.
TEST(GlobalPlanner, APatchTooSmallForAViewpointGetsNone) {
  struct AllBut final : ObservedSurface {
    Eigen::Vector3f centre;
    float radius = 0;
    bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f&) const override { return (p - centre).norm() > radius; }
  };
  const SurfaceMesh box = test::box_block(4, 4, 4);
  const GlobalPlannerConfig config = small_config();
  ASSERT_EQ(config.viewpoints.min_new_targets, 3U);
  Eigen::Vector3f top_centre = Eigen::Vector3f::Zero();
  float top = -1e9F;
  for (const auto& v : box.vertices) top = std::max(top, v.z());
  for (const auto& v : box.vertices) top_centre += v / float(box.vertices.size());
  top_centre.z() = top;
  const CoverageTargets targets = sample_surface(box, config.effective_target_spacing());
  for (const float radius : {0.45F, 1.6F}) {
    AllBut open;
    open.centre = top_centre;
    open.radius = radius;
    std::size_t left = 0;
    for (std::size_t i = 0; i < targets.points.size(); ++i) left += open.observed(targets.points[i], targets.normals[i]) ? 0 : 1;
    GlobalPlanner planner(config);
    PlannerInput in = input_for(box);
    in.observed = &open;
    GlobalPlan plan;
    ASSERT_TRUE(planner.plan(in, plan).is_ok());
    if (left < 3) {
      ASSERT_GE(left, 1U) << "the small patch holds a target";
      EXPECT_TRUE(plan.route.order.empty()) << left << " open targets";
      EXPECT_EQ(plan.stats.coverable, 0U);
    } else {
      EXPECT_FALSE(plan.route.order.empty()) << left << " open targets";
      EXPECT_EQ(plan.stats.coverable, left);
    }
  }
}

// A camera that never sees what a viewpoint was planned to see (the model's frustum and the
// gimbal's disagree at the edge of the view) would keep that viewpoint first for ever, the
// drone circling it: the water tower's livelock. Three cycles at it write its targets off.
TEST(GlobalPlannerMissedTargets, WhatTheCameraKeepsMissingFromItsViewpointIsWrittenOffAfterThreeCycles) {
  for (const bool consistency : {true, false}) {
    GlobalPlannerConfig config = small_config();
    config.consistency = consistency;
    config.viewpoints.min_new_targets = 1;  // the set whose nearest viewpoint heads the route afresh too
    ASSERT_EQ(config.missed.misses_to_write_off, 3U);
    GlobalPlanner planner(config);
    const SurfaceMesh box = test::box_block(4, 4, 4);
    GlobalPlan plan;
    ASSERT_TRUE(planner.plan(input_for(box), plan).is_ok());
    ASSERT_FALSE(plan.route.order.empty());
    const Eigen::Vector3f lead = plan.viewpoints[plan.route.order.front()].position;
    PlannerInput at_lead = input_for(box);
    at_lead.drone.position = lead;
    std::size_t open_before = 0;
    for (int cycle = 1; cycle <= 2; ++cycle) {
      ASSERT_TRUE(planner.plan(at_lead, plan).is_ok());
      EXPECT_GT(plan.stats.missed, 0U) << "cycle " << cycle;
      EXPECT_EQ(plan.stats.written_off_cells, 0U) << "cycle " << cycle;
      ASSERT_FALSE(plan.route.order.empty());
      EXPECT_LT((plan.viewpoints[plan.route.order.front()].position - lead).norm(), 1e-4F)
          << "the viewpoint at the drone still heads the route (cycle " << cycle << ", consistency " << consistency << ")";
      open_before = plan.stats.targets;
    }
    ASSERT_TRUE(planner.plan(at_lead, plan).is_ok());
    EXPECT_GT(plan.stats.written_off_cells, 0U);
    EXPECT_LT(plan.stats.targets, open_before) << "written-off targets are no longer open";
    for (const Viewpoint& vp : plan.viewpoints)
      EXPECT_GT((vp.position - lead).norm(), 1e-4F) << "the viewpoint of the missed view is gone (consistency " << consistency << ")";
    planner.reset();
    ASSERT_TRUE(planner.plan(at_lead, plan).is_ok());
    EXPECT_EQ(plan.stats.written_off_cells, 0U) << "a reset forgets the misses";
  }
}

// Flying past, or anywhere but at the route's first viewpoint, is no miss.
TEST(GlobalPlannerMissedTargets, OnlyCyclesAtTheFirstViewpointCountAsMisses) {
  GlobalPlanner planner(small_config());
  const SurfaceMesh box = test::box_block(4, 4, 4);
  GlobalPlan plan;
  ASSERT_TRUE(planner.plan(input_for(box), plan).is_ok());
  ASSERT_FALSE(plan.route.order.empty());
  const Eigen::Vector3f lead = plan.viewpoints[plan.route.order.front()].position;
  const Eigen::Vector3f start = input_for(box).drone.position;
  PlannerInput on_the_way = input_for(box);
  // 2 m short of it, on the way there: outside the 1.5 m release radius.
  on_the_way.drone.position = lead + 2.0F * (start - lead).normalized();
  for (int cycle = 0; cycle < 5; ++cycle) {
    ASSERT_TRUE(planner.plan(on_the_way, plan).is_ok());
    EXPECT_EQ(plan.stats.missed, 0U);
    EXPECT_EQ(plan.stats.written_off_cells, 0U);
  }
}

TEST(GlobalPlanningStage, PublishesEachGoodRouteAndKeepsItThroughAFailedCycle) {
  GlobalPlanningStage stage(small_config());
  GlobalPath path;
  EXPECT_FALSE(stage.output().read(path));  // nothing yet
  const SurfaceMesh box = test::box_block(4, 4, 4);
  ASSERT_TRUE(stage.run_cycle(input_for(box), platform::Nanos(1'000'000'000)).is_ok());
  ASSERT_TRUE(stage.output().read(path));
  EXPECT_EQ(path.cycle, 1U);
  EXPECT_EQ(path.count, stage.last_plan().route.path.size());
  EXPECT_GT(path.count, 0U);
  EXPECT_FALSE(path.truncated);
  EXPECT_EQ(path.t_pub, platform::Nanos(1'000'000'000));
  // A broken prediction: an error, counted, and the route the local planner reads stays.
  SurfaceMesh open = box;
  open.triangles.pop_back();
  EXPECT_FALSE(stage.run_cycle(input_for(open), platform::Nanos(2'000'000'000)).is_ok());
  EXPECT_EQ(stage.stats().failures, 1U);
  EXPECT_NE(stage.last_error().find("not closed"), std::string::npos);
  GlobalPath still;
  ASSERT_TRUE(stage.output().read(still));
  EXPECT_EQ(still.cycle, 1U);
  EXPECT_EQ(still.count, path.count);
  EXPECT_EQ(stage.stats().cycles, 2U);
  EXPECT_GT(stage.stats().max_ms, 0.0);
}

}  // namespace
}  // namespace flyco::planning
