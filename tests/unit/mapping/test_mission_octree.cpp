// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>

#include "flyco/mapping/mission_octree.hpp"

namespace flyco::mapping {
namespace {

OccupancyMapConfig small() {
  OccupancyMapConfig c;
  c.size_voxels = {64, 64, 32};
  return c;
}

std::vector<LabeledPoint> wall(float x, float y0, PointLabel label) {
  std::vector<LabeledPoint> pts;
  for (float y = y0; y <= y0 + 1.0F; y += 0.05F)
    for (float z = 0.2F; z <= 1.0F; z += 0.05F) pts.push_back({{x, y, z}, label});
  return pts;
}

TEST(MissionOctree, KeepsWhatScrollsOutOfTheWindowAndWritesReadableFiles) {
  OccupancyMap map(small());
  TargetMap targets;
  MissionOctree tree(map.resolution());
  const auto first = wall(2.0F, -0.5F, PointLabel::kTarget);
  map.integrate(first, {0, 0, 0.5F});
  targets.add(first);
  EXPECT_GT(tree.absorb(map).voxels, 0U);
  EXPECT_EQ(tree.absorb(map).voxels, 0U) << "nothing changed since the last drain";
  // Fly 20 m away: the first wall leaves the 6.4 m window but stays in the mission octree.
  ASSERT_TRUE(map.recenter({20, 0, 0.5F}));
  ASSERT_EQ(map.state({2.02F, 0.02F, 0.52F}), VoxelState::kUnknown);
  map.integrate(wall(22.0F, -0.5F, PointLabel::kNonTarget), {20, 0, 0.5F});
  tree.absorb(map);
  tree.absorb_targets(targets);
  float lo = 0;
  ASSERT_TRUE(tree.log_odds_at({2.02F, 0.02F, 0.52F}, lo));
  EXPECT_GT(lo, 0.0F) << "the first wall is still occupied in the mission copy";
  ASSERT_TRUE(tree.log_odds_at({1.0F, 0.02F, 0.52F}, lo));
  EXPECT_LT(lo, 0.0F) << "the space in front of it is free";
  EXPECT_GT(tree.occupied_leaves(), tree.target_leaves());
  EXPECT_EQ(tree.target_leaves(), targets.voxel_count());

  const auto dir = std::filesystem::temp_directory_path() / "flyco_mission_octree_test";
  std::filesystem::create_directories(dir);
  const std::string stem = (dir / "map").string();
  ASSERT_TRUE(tree.write(stem).is_ok());
  // Read back with OctoMap itself, as the ground station would.
  octomap::OcTree occupancy(0.1), target(0.1);
  ASSERT_TRUE(occupancy.readBinary(stem + ".bt"));
  ASSERT_TRUE(target.readBinary(stem + "_target.bt"));
  const octomap::OcTreeNode* hit = occupancy.search(22.02, 0.02, 0.52);
  ASSERT_NE(hit, nullptr);
  EXPECT_TRUE(occupancy.isNodeOccupied(hit));
  ASSERT_NE(target.search(2.02, 0.02, 0.52), nullptr) << "a target voxel";
  EXPECT_EQ(target.search(22.02, 0.02, 0.52), nullptr) << "the other wall is not target";
  EXPECT_FALSE(std::filesystem::exists(stem + ".bt.partial"));
  std::filesystem::remove_all(dir);
}

TEST(MissionOctree, ReportsAnUnwritablePath) {
  MissionOctree tree(0.1);
  const platform::Status s = tree.write("/nonexistent-dir/map");
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("/nonexistent-dir/map.bt"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace flyco::mapping
