// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <limits>

#include "flyco/mapping/target_map.hpp"

namespace flyco::mapping {
namespace {

TEST(TargetMap, KeepsEveryTargetVoxelAndItsShare) {
  TargetMap map;
  std::vector<LabeledPoint> scan;
  for (int i = 0; i < 50; ++i) scan.push_back({{0.1F * float(i) + 0.05F, -30.0F, 2.0F}, PointLabel::kTarget});
  const TargetAddStats s = map.add(scan);
  EXPECT_EQ(s.target_points, 50U);
  EXPECT_EQ(s.new_voxels, 50U);
  EXPECT_EQ(map.voxel_count(), 50U);
  // The same voxels seen again add votes, not voxels.
  EXPECT_EQ(map.add(scan).new_voxels, 0U);
  EXPECT_EQ(map.voxel_count(), 50U);
  std::vector<TargetVoxel> out;
  map.export_voxels(out);
  ASSERT_EQ(out.size(), 50U);
  for (const TargetVoxel& v : out) {
    EXPECT_FLOAT_EQ(v.share, 1.0F);
    EXPECT_NEAR(v.centre.y(), -29.95F, 1e-4F) << "voxel centre";
  }
}

TEST(TargetMap, NonTargetVotesTakeALeakedLabelBack) {
  TargetMap map;
  const Eigen::Vector3f p(5.02F, 1.03F, 0.04F);
  map.add(std::vector<LabeledPoint>{{p, PointLabel::kTarget}});
  EXPECT_FLOAT_EQ(map.share(p), 1.0F);
  // Refinement relabels the voxel as background in later scans.
  std::vector<LabeledPoint> corrected(3, {p, PointLabel::kNonTarget});
  map.add(corrected);
  EXPECT_FLOAT_EQ(map.share(p), 0.25F);
  std::vector<TargetVoxel> out;
  map.export_voxels(out);
  EXPECT_TRUE(out.empty()) << "below min_target_share";
  EXPECT_EQ(map.voxel_count(), 1U) << "the voxel is remembered";
  // Non-target points never create voxels.
  map.add(std::vector<LabeledPoint>{{{9, 9, 9}, PointLabel::kNonTarget}});
  EXPECT_EQ(map.voxel_count(), 1U);
  EXPECT_LT(map.share({9, 9, 9}), 0.0F);
}

TEST(TargetMap, FullTableAndBadPointsAreCountedNotStored) {
  TargetMap map({.capacity = 16});
  std::vector<LabeledPoint> scan;
  for (int i = 0; i < 20; ++i) scan.push_back({{float(i), 0, 0}, PointLabel::kTarget});
  scan.push_back({{std::numeric_limits<float>::quiet_NaN(), 0, 0}, PointLabel::kTarget});
  scan.push_back({{1e7F, 0, 0}, PointLabel::kTarget});
  const TargetAddStats s = map.add(scan);
  EXPECT_EQ(map.voxel_count(), 16U);
  EXPECT_EQ(s.dropped_full, 4U);
  EXPECT_EQ(s.rejected, 2U) << "NaN and beyond the key range";
}

}  // namespace
}  // namespace flyco::mapping
