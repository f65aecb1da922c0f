// SPDX-License-Identifier: Apache-2.0
// The hold on surface only the newest prediction has: such a target waits for the next
// prediction, the rest (and what the camera saw) reads as before, and the planner then plans
// for the part both predictions share.
#include <gtest/gtest.h>

#include <algorithm>

#include "flyco/planning/global_planner.hpp"
#include "flyco/planning/new_surface_hold.hpp"
#include "small_planner_config.hpp"
#include "voxel_solids.hpp"

namespace flyco::planning {
namespace {

TriangleBvh bvh_of(const SurfaceMesh& mesh) {
  TriangleBvh bvh;
  bvh.build(mesh);
  return bvh;
}

// A 4 m cube at the origin; and that cube with a second one 8 m along x.
SurfaceMesh one_cube() { return test::voxel_solid(4, 4, 4, 1.0F, {0, 0, 0}, [](int, int, int) { return true; }); }
SurfaceMesh two_cubes() {
  return test::voxel_solid(16, 4, 4, 1.0F, {0, 0, 0}, [](int i, int, int) { return i < 4 || i >= 12; });
}

TEST(NewSurfaceHold, HoldsOnlyWhatThePreviousPredictionLacks) {
  NewSurfaceHold hold({.tolerance = 1.0F, .predictions = 2});
  hold.push(bvh_of(one_cube()));
  EXPECT_FALSE(hold.held({2, 0, 2}));     // on the first cube's -y face
  EXPECT_FALSE(hold.held({2, -0.6F, 2}));  // that face moved 0.6 m out: the same surface, jittered
  EXPECT_TRUE(hold.held({14, 0, 2}));     // the second cube's -y face: only the newest has it
  EXPECT_TRUE(hold.observed({14, 0, 2}, {0, -1, 0}));
  EXPECT_FALSE(hold.observed({2, 0, 2}, {0, -1, 0}));
}

TEST(NewSurfaceHold, HoldsNothingWithoutAPreviousPredictionOrWhenOff) {
  NewSurfaceHold first;
  EXPECT_FALSE(first.held({14, 0, 2}));
  first.push(TriangleBvh{});  // no surface before the first prediction
  EXPECT_FALSE(first.held({14, 0, 2}));
  NewSurfaceHold no_tolerance({.tolerance = 0.0F});
  no_tolerance.push(bvh_of(one_cube()));
  EXPECT_FALSE(no_tolerance.held({14, 0, 2}));
  NewSurfaceHold one_prediction({.tolerance = 1.0F, .predictions = 1});
  one_prediction.push(bvh_of(one_cube()));
  EXPECT_FALSE(one_prediction.held({14, 0, 2}));
}

TEST(NewSurfaceHold, WithThreePredictionsASurfaceMustBeInBothEarlierOnes) {
  NewSurfaceHold hold({.tolerance = 1.0F, .predictions = 3});
  hold.push(bvh_of(one_cube()));
  hold.push(bvh_of(two_cubes()));  // the second cube came in the prediction before the newest
  EXPECT_TRUE(hold.held({14, 0, 2}));
  EXPECT_FALSE(hold.held({2, 0, 2}));
  hold.push(bvh_of(two_cubes()));  // and stayed: the one-cube prediction is dropped
  EXPECT_FALSE(hold.held({14, 0, 2}));
  hold.push(bvh_of(one_cube()));  // it went again: the newest that has it waits once more
  EXPECT_TRUE(hold.held({14, 0, 2}));
  hold.reset();
  EXPECT_FALSE(hold.held({14, 0, 2}));
}

TEST(NewSurfaceHold, WhatTheCameraSawStaysObserved) {
  struct SeenBelowTwoMetres final : ObservedSurface {
    bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f&) const override { return p.z() < 2; }
  } seen;
  NewSurfaceHold hold;
  hold.push(bvh_of(one_cube()));
  hold.set_seen(&seen);
  EXPECT_TRUE(hold.observed({2, 0, 1}, {0, -1, 0}));   // seen, not held
  EXPECT_FALSE(hold.observed({2, 0, 3}, {0, -1, 0}));  // neither
}

float farthest_x(const GlobalPlan& plan) {
  float x = -1e9F;
  for (const Viewpoint& vp : plan.viewpoints) x = std::max(x, vp.position.x());
  return x;
}

TEST(NewSurfaceHold, ThePlannerPlansForTheSecondCubeOnlyOnceTwoPredictionsHaveIt) {
  const SurfaceMesh newest = two_cubes();
  PlannerInput in;
  in.mesh = &newest;
  in.drone.position = {2, -12, 2};
  NewSurfaceHold hold;
  in.observed = &hold;

  hold.push(bvh_of(one_cube()));  // the second cube is new in this prediction
  GlobalPlan held_plan;
  ASSERT_TRUE(GlobalPlanner(test::small_planner_config()).plan(in, held_plan).is_ok());
  ASSERT_FALSE(held_plan.viewpoints.empty());
  // Only the first cube's surface is planned for: every viewpoint sees it from within the
  // viewing distance, none is placed for the far cube (which starts at x = 12).
  EXPECT_LT(farthest_x(held_plan), 4 + test::small_planner_config().viewpoints.viewing_distance + 0.5F);

  hold.push(bvh_of(newest));  // the next prediction kept it
  GlobalPlan plan;
  ASSERT_TRUE(GlobalPlanner(test::small_planner_config()).plan(in, plan).is_ok());
  EXPECT_GT(farthest_x(plan), 12.0F);
  EXPECT_GT(plan.stats.targets, held_plan.stats.targets + held_plan.stats.targets / 2);
}

}  // namespace
}  // namespace flyco::planning
