// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flyco/mapping/distance_field.hpp"

namespace flyco::mapping {
namespace {

OccupancyMapConfig window() {
  OccupancyMapConfig c;
  c.size_voxels = {64, 64, 32};  // 6.4 x 6.4 x 3.2 m
  c.max_clear_range = 8.0F;
  return c;
}

// Exact distance from voxel centre `v` to the nearest occupied voxel centre, capped.
float brute_force(const OccupancyMap& map, const Eigen::Vector3i& v, float cap) {
  const int r = int(std::ceil(cap / map.resolution()));
  float best = cap;
  for (int dz = -r; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (map.occupied(v.x() + dx, v.y() + dy, v.z() + dz))
          best = std::min(best, float(std::sqrt(dx * dx + dy * dy + dz * dz) * map.resolution()));
      }
  return best;
}

// Worst and mean error of the field against brute force over every voxel of the window.
std::pair<float, float> errors(const OccupancyMap& map, const DistanceField& field) {
  float worst = 0, sum = 0;
  int n = 0;
  const Eigen::Vector3i o = map.window_origin();
  const auto& s = map.config().size_voxels;
  // Every third voxel along each axis keeps the brute force affordable in a debug build.
  for (int z = 0; z < s.z(); z += 3)
    for (int y = 0; y < s.y(); y += 3)
      for (int x = 0; x < s.x(); x += 3) {
        const Eigen::Vector3i v = o + Eigen::Vector3i(x, y, z);
        const Eigen::Vector3f centre = (v.cast<float>() + Eigen::Vector3f::Constant(0.5F)) * float(map.resolution());
        const float e = std::abs(field.distance(centre) - brute_force(map, v, field.max_distance()));
        worst = std::max(worst, e);
        sum += e;
        ++n;
      }
  return {worst, sum / float(n)};
}

std::vector<LabeledPoint> wall_at(float x) {
  std::vector<LabeledPoint> pts;
  for (float y = -1.5F; y <= 1.5F; y += 0.05F)
    for (float z = -1.0F; z <= 1.0F; z += 0.05F) pts.push_back({{x, y, z}, PointLabel::kNonTarget});
  return pts;
}

TEST(DistanceField, MatchesBruteForceAfterInsertions) {
  OccupancyMap map(window());
  DistanceField field(map, {.max_distance = 0.6F});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.5F, 2.5F), h(-1.2F, 1.2F);
  std::vector<LabeledPoint> pts;
  for (int i = 0; i < 60; ++i) pts.push_back({{u(rng), u(rng), h(rng)}, PointLabel::kNonTarget});
  map.integrate(pts, {0.05F, 0.05F, 0.05F});
  const DistanceUpdateStats s = field.update();
  EXPECT_FALSE(s.queue_overflow);
  EXPECT_GT(s.lowered, 0U);
  const auto [worst, mean] = errors(map, field);
  std::printf("distance field vs brute force after insertions: worst %.3f m, mean %.4f m\n", worst, mean);
  EXPECT_LE(worst, 0.1F) << "brushfire propagation is within a voxel of exact";
  EXPECT_LE(mean, 0.01F);
  EXPECT_EQ(field.distance(pts[0].position), 0.0F);
}

TEST(DistanceField, FollowsObstaclesThatDisappear) {
  OccupancyMap map(window());
  DistanceField field(map, {.max_distance = 0.6F});
  const Eigen::Vector3f origin(-2.5F, 0.05F, 0.05F);
  map.integrate(wall_at(0.0F), origin);
  field.update();
  EXPECT_NEAR(field.distance({0.55F, 0.05F, 0.05F}), 0.5F, 0.06F);
  // The wall goes; rays now reach a wall 1.5 m further and clear the old one.
  for (int i = 0; i < 6; ++i) {
    map.integrate(wall_at(1.5F), origin);
    const DistanceUpdateStats s = field.update();
    EXPECT_FALSE(s.queue_overflow);
  }
  ASSERT_FALSE(map.occupied(map.voxel_of({0.02F, 0.02F, 0.02F}))) << "the old wall is cleared where rays pass";
  // Only the old wall's rim (outside the new rays' cone) is left near this point.
  EXPECT_GT(field.distance({0.55F, 0.05F, 0.05F}), 0.5F);
  EXPECT_NEAR(field.distance({1.05F, 0.05F, 0.05F}), 0.5F, 0.06F) << "half a metre before the new wall";
  const auto [worst, mean] = errors(map, field);
  std::printf("distance field vs brute force after removals: worst %.3f m, mean %.4f m\n", worst, mean);
  EXPECT_LE(worst, 0.1F);
  EXPECT_LE(mean, 0.01F);
}

TEST(DistanceField, GradientPointsAwayFromTheObstacle) {
  OccupancyMap map(window());
  DistanceField field(map, {.max_distance = 2.0F});
  map.integrate(wall_at(1.0F), {-2.0F, 0.05F, 0.05F});
  field.update();
  Eigen::Vector3f g;
  const float d = field.distance_and_gradient({0.35F, 0.05F, 0.05F}, g);
  EXPECT_NEAR(d, 0.7F, 0.06F);
  EXPECT_LT(g.x(), -0.8F) << "distance grows away from the wall at x = 1";
  EXPECT_NEAR(g.y(), 0.0F, 0.2F);
  EXPECT_EQ(field.distance({-3.0F, 3.0F, 1.5F}), field.max_distance()) << "capped far away";
}

}  // namespace
}  // namespace flyco::mapping

namespace flyco::mapping {
namespace {

// The window moving either way: the field must keep what stays in the window and forget only
// the slabs that the new space takes over.
TEST(DistanceField, FollowsTheWindowInBothDirections) {
  for (const float move : {-1.0F, 1.0F}) {
    OccupancyMapConfig c;
    c.size_voxels = {64, 64, 32};  // x from -3.2 to 3.2 m
    OccupancyMap map(c);
    DistanceField field(map, {.max_distance = 0.6F});
    // A wall near the end of the window that stays in it.
    const float wall_x = move < 0 ? -2.45F : 2.45F;
    std::vector<LabeledPoint> wall;
    for (float y = -1.0F; y <= 1.0F; y += 0.05F)
      for (float z = -0.5F; z <= 0.5F; z += 0.05F) wall.push_back({{wall_x, y, z}, PointLabel::kNonTarget});
    map.integrate(wall, {0.05F, 0.05F, 0.05F});
    field.update();
    ASSERT_EQ(field.distance({wall_x, 0.02F, 0.02F}), 0.0F);
    ASSERT_TRUE(map.recenter({move, 0.0F, 0.0F}));
    map.integrate(wall, {0.05F, 0.05F, 0.05F});  // the same wall: nothing flips
    field.update();
    EXPECT_EQ(field.distance({wall_x, 0.02F, 0.02F}), 0.0F) << "move " << move;
    EXPECT_NEAR(field.distance({wall_x - std::copysign(0.3F, move), 0.02F, 0.02F}), 0.3F, 0.06F) << "move " << move;
    const auto [worst, mean] = errors(map, field);
    EXPECT_LE(worst, 0.1F) << "move " << move;
  }
}

}  // namespace
}  // namespace flyco::mapping
