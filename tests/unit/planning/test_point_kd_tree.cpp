// SPDX-License-Identifier: Apache-2.0
// The nanoflann-backed point index: nearest, radius and within-distance queries agree with a
// brute-force scan, and an empty tree answers nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "flyco/planning/point_kd_tree.hpp"
#include "uniform_points.hpp"

namespace flyco::planning {
namespace {

std::vector<Eigen::Vector3f> random_points(std::size_t n, std::uint32_t seed) { return test::uniform_points(n, seed, 5.0F); }

float brute_nearest(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& q) {
  float best = std::numeric_limits<float>::infinity();
  for (const auto& p : points) best = std::min(best, (p - q).norm());
  return best;
}

TEST(PointKdTree, NearestAndWithinMatchABruteForceScan) {
  const std::vector<Eigen::Vector3f> points = random_points(500, 1);
  PointKdTree tree;
  tree.build(points);
  ASSERT_EQ(tree.size(), points.size());
  std::vector<std::uint32_t> found;
  for (const Eigen::Vector3f& q : random_points(50, 2)) {
    EXPECT_FLOAT_EQ((tree.point(tree.nearest(q)) - q).norm(), brute_nearest(points, q));
    tree.within(q, 1.5F, found);
    std::size_t expected = 0;
    for (const auto& p : points) expected += (p - q).norm() <= 1.5F;
    EXPECT_EQ(found.size(), expected);
    for (const std::uint32_t i : found) EXPECT_LE((points[i] - q).norm(), 1.5F + 1e-5F);
  }
}

TEST(PointKdTree, NearMaskMarksTheQueriesWithAPointWithinTheRadius) {
  const std::vector<Eigen::Vector3f> points = random_points(300, 3);
  const std::vector<Eigen::Vector3f> queries = random_points(200, 4);
  PointKdTree tree;
  tree.build(points);
  std::vector<std::uint8_t> mask(7, 1);  // overwritten, resized to the queries
  tree.near_mask(queries, 0.8F, mask);
  ASSERT_EQ(mask.size(), queries.size());
  std::size_t near = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const bool expected = brute_nearest(points, queries[i]) <= 0.8F;
    EXPECT_EQ(mask[i] != 0, expected) << queries[i].transpose();
    near += expected;
  }
  EXPECT_GT(near, 0U);
  EXPECT_LT(near, queries.size()) << "the radius splits the queries, or the test shows nothing";
}

TEST(PointKdTree, AnyWithinCountsAPointAtTheRadiusAndNotBeyondIt) {
  const std::vector<Eigen::Vector3f> points = {{0.0F, 0.0F, 0.0F}, {3.0F, 0.0F, 0.0F}};
  PointKdTree tree;
  tree.build(points);
  EXPECT_TRUE(tree.any_within({1.0F, 0.0F, 0.0F}, 1.0F));
  EXPECT_TRUE(tree.any_within({2.5F, 0.0F, 0.0F}, 0.6F));
  EXPECT_FALSE(tree.any_within({1.5F, 0.0F, 0.0F}, 1.4F));
  EXPECT_FALSE(tree.any_within({0.0F, 0.0F, 5.0F}, 4.9F));
}

TEST(PointKdTree, AnEmptyTreeFindsNothingNear) {
  PointKdTree tree;
  tree.build({});
  EXPECT_EQ(tree.size(), 0U);
  std::vector<std::uint32_t> found{1, 2};
  tree.within(Eigen::Vector3f::Zero(), 10.0F, found);
  EXPECT_TRUE(found.empty());
  std::vector<std::uint8_t> mask;
  const std::vector<Eigen::Vector3f> queries = random_points(5, 5);
  tree.near_mask(queries, 10.0F, mask);
  EXPECT_EQ(mask, std::vector<std::uint8_t>(5, 0));
  EXPECT_FALSE(tree.any_within(Eigen::Vector3f::Zero(), 10.0F));
}

}  // namespace
}  // namespace flyco::planning
