// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/hal/sim/coverage_evaluator.hpp"
#include "sim_test_scenes.hpp"

namespace flyco::hal::sim {
namespace {

// Optical frame looking along world +x from `position`.
SensorPose looking_east(Vec3 position) { return {position, {0, 0, 1, -1, 0, 0, 0, -1, 0}}; }
// Looking along world -x.
SensorPose looking_west(Vec3 position) { return {position, {0, 0, -1, 1, 0, 0, 0, -1, 0}}; }

CameraIntrinsics wide() { return {640, 480, 200, 200, 319.5, 239.5}; }

TEST(Coverage, SamplesCoverTheSurfaceArea) {
  World w;
  const auto id = w.add_mesh("cube", ObjectRole::kTarget, test::box(10, -1, 0, 12, 1, 2));
  ASSERT_TRUE(w.commit());
  CoverageEvaluator eval(w, id);
  EXPECT_NEAR(eval.surface_area(), 24.0, 1e-4);  // 6 faces of 2 x 2 m
  EXPECT_GT(eval.samples().size(), 24.0 / (0.05 * 0.05));
  EXPECT_EQ(eval.completeness(), 0.0);
}

TEST(Coverage, OneSideSeenFromTheFrontIsOneSixth) {
  World w;
  const auto id = w.add_mesh("cube", ObjectRole::kTarget, test::box(10, -1, 0, 12, 1, 2));
  ASSERT_TRUE(w.commit());
  CoverageEvaluator eval(w, id, {.max_incidence_deg = 60});
  eval.observe(looking_east({0, 0, 1}), wide());
  // Only the west face is within 60 deg of incidence (top and sides are grazing).
  EXPECT_NEAR(eval.completeness(), 1.0 / 6.0, 0.01);
  eval.observe(looking_west({22, 0, 1}), wide());
  EXPECT_NEAR(eval.completeness(), 2.0 / 6.0, 0.01);
}

TEST(Coverage, OccludersRangeAndFrustumCount) {
  World w;
  const auto id = w.add_mesh("cube", ObjectRole::kTarget, test::box(10, -1, 0, 12, 1, 2));
  w.add_mesh("wall", ObjectRole::kClutter, test::box(5, -5, 0, 5.5, 5, 5));
  ASSERT_TRUE(w.commit());
  CoverageEvaluator eval(w, id, {.max_range = 30, .max_incidence_deg = 60});
  eval.observe(looking_east({0, 0, 1}), wide());
  EXPECT_EQ(eval.completeness(), 0.0) << "hidden behind the wall";
  eval.observe(looking_west({60, 0, 1}), wide());
  EXPECT_EQ(eval.completeness(), 0.0) << "out of range";
  eval.observe(looking_west({30, 50, 1}), wide());
  EXPECT_EQ(eval.completeness(), 0.0) << "outside the frustum";
  eval.observe(looking_west({20, 0, 1}), wide());
  EXPECT_NEAR(eval.completeness(), 1.0 / 6.0, 0.01);
}

TEST(Coverage, AnOuterSurfaceIsMeasuredWithTheWorldOccluding) {
  // The target's mesh is a cube with a wall inside it (faces no camera outside reaches); the
  // measure runs over its outside, a cube 5 cm larger, occluded by the world's real faces.
  World w;
  w.add_mesh("cube", ObjectRole::kTarget, test::box(10, -1, 0, 12, 1, 2));
  w.add_mesh("inner wall", ObjectRole::kTarget, test::box(10.9F, -0.9F, 0.1F, 11.1F, 0.9F, 1.9F));
  w.add_mesh("occluder", ObjectRole::kClutter, test::box(5, 2, 0, 5.5, 6, 5));
  ASSERT_TRUE(w.commit());
  CoverageEvaluator eval(w, test::box(9.95F, -1.05F, -0.05F, 12.05F, 1.05F, 2.05F), {.max_incidence_deg = 60});
  EXPECT_NEAR(eval.surface_area(), 6 * 2.1 * 2.1, 1e-3);
  eval.observe(looking_east({0, 0, 1}), wide());
  EXPECT_NEAR(eval.completeness(), 1.0 / 6.0, 0.01) << "the west face, seen in front of the real one";
  eval.observe(looking_west({22, 0, 1}), wide());
  EXPECT_NEAR(eval.completeness(), 2.0 / 6.0, 0.01);
}

TEST(Coverage, TheGridMeasureNeedsTwoDistinctViewsPerCell) {
  World w;
  const auto id = w.add_mesh("cube", ObjectRole::kTarget, test::box(10, -1, 0, 12, 1, 2));
  ASSERT_TRUE(w.commit());
  CoverageEvaluator eval(w, id, {.max_incidence_deg = 60, .min_views = 2});
  // 0.05 m cells over a 2 m cube: 40 x 40 per face, shared along the edges.
  EXPECT_NEAR(double(eval.cell_count()), 6 * 40 * 40, 6 * 40 * 40 * 0.06);
  eval.observe(looking_east({0, 0, 1}), wide());
  EXPECT_EQ(eval.grid_completeness(), 0.0) << "one image cannot triangulate";
  EXPECT_EQ(eval.completeness(), 0.0);
  eval.observe(looking_east({0, 0, 1}), wide());
  EXPECT_NEAR(eval.grid_completeness(), 1.0 / 6.0, 0.02) << "the second view recalls the west face";
  EXPECT_NEAR(eval.completeness(), 1.0 / 6.0, 0.01);
  eval.observe(looking_west({22, 0, 1}), wide());
  EXPECT_NEAR(eval.grid_completeness(), 1.0 / 6.0, 0.02) << "the east face seen once only";
  eval.observe(looking_west({21, 0.5, 1.5}), wide());
  EXPECT_NEAR(eval.grid_completeness(), 2.0 / 6.0, 0.03);
}

}  // namespace
}  // namespace flyco::hal::sim
