// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flyco/mapping/occupancy_map.hpp"
#include "small_window.hpp"

namespace flyco::mapping {
namespace {


// A wall of points at x = 3 m, seen from the origin.
std::vector<LabeledPoint> wall(float x, PointLabel label) {
  std::vector<LabeledPoint> pts;
  for (float y = -1.0F; y <= 1.0F; y += 0.05F)
    for (float z = 0.2F; z <= 1.5F; z += 0.05F) pts.push_back({{x, y, z}, label});
  return pts;
}

TEST(OccupancyMap, HitsAreOccupiedAndRaysClearSpace) {
  OccupancyMap map(test::small_window());
  const Eigen::Vector3f origin(0, 0, 1);
  EXPECT_EQ(map.state({1.5F, 0, 1}), VoxelState::kUnknown);
  const IntegrationStats s = map.integrate(wall(3.0F, PointLabel::kTarget), origin);
  EXPECT_GT(s.hits, 0U);
  EXPECT_GT(s.misses, 0U);
  EXPECT_EQ(map.state({3.02F, 0.02F, 1.02F}), VoxelState::kOccupied);
  EXPECT_EQ(map.state({1.5F, 0, 1}), VoxelState::kFree);
  EXPECT_EQ(map.state({4.0F, 0, 1}), VoxelState::kUnknown) << "behind the wall";
  EXPECT_EQ(map.state({1.5F, 3, 1}), VoxelState::kUnknown) << "no ray went there";
  EXPECT_FLOAT_EQ(map.target_share({3.02F, 0.02F, 1.02F}), 1.0F);
  EXPECT_EQ(s.became_occupied, map.changed_voxels().size());
}

TEST(OccupancyMap, EachVoxelUpdatesOncePerScanAndHitsWin) {
  OccupancyMap map(test::small_window());
  // Many points in the same voxel, and a ray through a voxel another point hit.
  std::vector<LabeledPoint> pts(50, LabeledPoint{{2.05F, 0.05F, 1.05F}, PointLabel::kNonTarget});
  pts.push_back({{4.05F, 0.05F, 1.05F}, PointLabel::kNonTarget});  // its ray passes (2.05, .05, 1.05)
  const IntegrationStats s = map.integrate(pts, {0.05F, 0.05F, 1.05F});
  EXPECT_EQ(s.hits, 2U);
  EXPECT_EQ(map.state({2.05F, 0.05F, 1.05F}), VoxelState::kOccupied);
  EXPECT_FLOAT_EQ(map.target_share({2.05F, 0.05F, 1.05F}), 0.0F);
}

TEST(OccupancyMap, RepeatedFreeObservationsClearAnOccupiedVoxel) {
  OccupancyMap map(test::small_window());
  const Eigen::Vector3f origin(0, 0, 1);
  map.integrate(wall(2.0F, PointLabel::kUnlabeled), origin);
  ASSERT_EQ(map.state({2.02F, 0.02F, 1.02F}), VoxelState::kOccupied);
  // The wall is gone: rays now reach 4 m through where it stood.
  IntegrationStats s;
  for (int i = 0; i < 5; ++i) s = map.integrate(wall(4.0F, PointLabel::kUnlabeled), origin);
  EXPECT_EQ(map.state({2.02F, 0.02F, 1.02F}), VoxelState::kFree);
  EXPECT_EQ(map.state({4.02F, 0.02F, 1.02F}), VoxelState::kOccupied);
}

TEST(OccupancyMap, NonFinitePointsAreCountedAndSkipped) {
  OccupancyMap map(test::small_window());
  std::vector<LabeledPoint> pts = wall(3.0F, PointLabel::kTarget);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.push_back({{nan, 0, 0}, PointLabel::kTarget});
  pts.push_back({{0, INFINITY, 0}, PointLabel::kTarget});
  const IntegrationStats s = map.integrate(pts, {0, 0, 1});
  EXPECT_EQ(s.rejected, 2U);
  EXPECT_EQ(map.state({3.02F, 0.02F, 1.02F}), VoxelState::kOccupied);
}

TEST(OccupancyMap, RaysClearOnlyUpToTheClearRangeAndHitsCountUpToTheHitRange) {
  OccupancyMapConfig c = test::small_window();
  c.max_clear_range = 2.0F;
  c.max_hit_range = 4.0F;
  OccupancyMap map(c);
  map.integrate(wall(3.5F, PointLabel::kUnlabeled), {0, 0, 1});
  EXPECT_EQ(map.state({1.5F, 0, 1}), VoxelState::kFree);
  EXPECT_EQ(map.state({2.7F, 0, 1}), VoxelState::kUnknown) << "beyond the clear range";
  EXPECT_EQ(map.state({3.52F, 0.02F, 1.02F}), VoxelState::kOccupied) << "within the hit range";
  OccupancyMap far(c);
  far.integrate(wall(4.5F, PointLabel::kUnlabeled), {0, 0, 1});
  EXPECT_EQ(far.state({4.52F, 0.02F, 1.02F}), VoxelState::kUnknown) << "beyond the hit range";
}

TEST(OccupancyMap, RecenteringForgetsWhatScrollsOutAndKeepsTheRest) {
  OccupancyMap map(test::small_window());
  map.integrate(wall(3.0F, PointLabel::kTarget), {0, 0, 1});
  map.integrate(wall(-3.0F, PointLabel::kTarget), {0, 0, 1});
  ASSERT_EQ(map.state({-2.98F, 0.02F, 1.02F}), VoxelState::kOccupied);
  map.recenter({4.0F, 0, 1});  // window now x in [-1, 9)
  EXPECT_FALSE(map.in_window(Eigen::Vector3f(-2.98F, 0.02F, 1.02F)));
  EXPECT_EQ(map.state({3.02F, 0.02F, 1.02F}), VoxelState::kOccupied) << "still inside";
  // The ring cells of x = -3 m now hold x = 7 m: they must read as unknown, not occupied.
  EXPECT_EQ(map.state({7.02F, 0.02F, 1.02F}), VoxelState::kUnknown);
  map.recenter({0, 0, 1});
  EXPECT_EQ(map.state({-2.98F, 0.02F, 1.02F}), VoxelState::kUnknown) << "forgotten, not restored";
}

}  // namespace
}  // namespace flyco::mapping

namespace flyco::mapping {
namespace {

TEST(OccupancyMapConfig, RejectsWhatTheRingCannotHold) {
  OccupancyMapConfig c;
  EXPECT_TRUE(validate(c).is_ok());
  c.size_voxels.y() = 100;
  const platform::Status s = validate(c);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("size_voxels.y"), std::string::npos) << s.message();
  c = {};
  c.occupied_threshold = 5.0F;
  EXPECT_FALSE(validate(c).is_ok());
  c = {};
  c.resolution = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(validate(c).is_ok());
}

TEST(OccupancyMap, DrainVisitsChangedVoxelsOnce) {
  OccupancyMapConfig c;
  c.size_voxels = {64, 64, 32};
  OccupancyMap map(c);
  map.integrate(std::vector<LabeledPoint>{{{1.05F, 0.05F, 0.05F}, PointLabel::kTarget}}, {0.05F, 0.05F, 0.05F});
  int occupied = 0, free = 0;
  map.drain_dirty([&](const VoxelSnapshot& v) {
    if (v.log_odds > 0) {
      ++occupied;
      EXPECT_EQ(v.voxel, Eigen::Vector3i(10, 0, 0));
      EXPECT_EQ(v.target_votes, 1);
    } else {
      ++free;
    }
  });
  EXPECT_EQ(occupied, 1);
  EXPECT_EQ(free, 10) << "the ray's voxels from the sensor up to the hit";
  int again = 0;
  map.drain_dirty([&](const VoxelSnapshot&) { ++again; });
  EXPECT_EQ(again, 0);
}

TEST(OccupancyMap, NonFiniteSensorOriginRejectsTheScan) {
  OccupancyMapConfig c;
  c.size_voxels = {64, 64, 32};
  OccupancyMap map(c);
  const IntegrationStats s = map.integrate(std::vector<LabeledPoint>{{{1, 0, 0}, PointLabel::kTarget}},
                                           {std::numeric_limits<float>::quiet_NaN(), 0, 0});
  EXPECT_EQ(s.rejected, 1U);
  EXPECT_EQ(map.state({1.0F, 0.0F, 0.0F}), VoxelState::kUnknown);
}

}  // namespace
}  // namespace flyco::mapping
