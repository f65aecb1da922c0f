// SPDX-License-Identifier: Apache-2.0
// The true surface the evaluations count (TruthSurface::evaluator): a box's bottom is left out
// when it lies on the ground or so little above it that no camera at or above 1 m could see it,
// and counted when it is high enough to be seen from below.
#include <gtest/gtest.h>

#include "delivery_evaluation.hpp"

namespace flyco::sim_app {
namespace {

// An axis-aligned box, each face wound so that its normal points out.
hal::sim::TriangleMesh box(std::array<float, 3> lo, std::array<float, 3> hi) {
  hal::sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
  // Corner index bits: x = 1, y = 2, z = 4. Quads counter-clockwise seen from outside.
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  m.colours.assign(m.triangles.size(), hal::sim::Rgb{200, 200, 200});
  return m;
}

// The area the evaluation counts of a 2 x 2 m box from `bottom` to 3.5 m.
double counted_area(float bottom) {
  hal::sim::World world;
  world.add_ground(50);
  const std::uint32_t id = world.add_mesh("target", hal::sim::ObjectRole::kTarget, box({0, 0, bottom}, {2, 2, 3.5F}));
  EXPECT_TRUE(world.commit().is_ok());
  const TruthSurface truth{.world = &world, .target = id, .outer = std::nullopt};
  return truth.evaluator({.grid = 0.05, .max_range = 8.0}).surface_area();
}

TEST(TruthSurface, LeavesOutABottomNoCameraCanSeeAndKeepsOneSeenFromBelow) {
  const auto sides_and_top = [](float bottom) { return 4 * 2 * (3.5 - bottom) + 4; };
  EXPECT_NEAR(counted_area(0.0F), sides_and_top(0.0F), 0.05) << "a bottom on the ground";
  EXPECT_NEAR(counted_area(0.6F), sides_and_top(0.6F), 0.05) << "a bottom 0.6 m up: a camera must be under it, below 1 m";
  EXPECT_NEAR(counted_area(2.0F), sides_and_top(2.0F) + 4, 0.05) << "a bottom 2 m up is seen from below";
}

}  // namespace
}  // namespace flyco::sim_app
