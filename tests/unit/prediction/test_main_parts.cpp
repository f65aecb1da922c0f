// SPDX-License-Identifier: Apache-2.0
// keep_main_parts (modules/common): detached handfuls of points go, parts of the body stay.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flyco/geometry/main_parts.hpp"

namespace flyco::geometry {
namespace {

// n points on a line from `from`, `step` apart along x.
void add_row(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3f& from, int n, float step) {
  for (int i = 0; i < n; ++i) out.push_back(from + Eigen::Vector3f(step * float(i), 0, 0));
}

TEST(MainParts, AHandfulOfPointsFarFromTheBodyIsDropped) {
  std::vector<Eigen::Vector3f> points;
  add_row(points, {0, 0, 0}, 400, 0.1F);  // the body: 40 m of wall
  add_row(points, {60, 20, 3}, 6, 0.3F);  // a tree, 20 m off
  std::vector<std::uint32_t> keep;
  const MainPartsStats s = keep_main_parts(points, 2.0F, 0.05, keep);
  EXPECT_EQ(s.parts, 2U);
  EXPECT_EQ(s.kept_parts, 1U);
  EXPECT_EQ(s.dropped_points, 6U);
  ASSERT_EQ(keep.size(), 400U);
  for (std::size_t i = 0; i < keep.size(); ++i) EXPECT_EQ(keep[i], i) << "input order kept";
}

TEST(MainParts, PartsAcrossAGapShorterThanTheLinkAreOne) {
  std::vector<Eigen::Vector3f> points;
  add_row(points, {0, 0, 0}, 100, 0.1F);
  add_row(points, {11.5F, 0, 0}, 3, 0.1F);  // 1.6 m on: neighbouring 2 m cells
  std::vector<std::uint32_t> keep;
  const MainPartsStats s = keep_main_parts(points, 2.0F, 0.05, keep);
  EXPECT_EQ(s.parts, 1U);
  EXPECT_EQ(keep.size(), points.size());
}

TEST(MainParts, TwoLargePartsBothStay) {
  // Two walls seen with their corner unseen: each is a large share of the other.
  std::vector<Eigen::Vector3f> points;
  add_row(points, {0, 0, 0}, 200, 0.1F);
  add_row(points, {0, 15, 0}, 50, 0.1F);
  std::vector<std::uint32_t> keep;
  const MainPartsStats s = keep_main_parts(points, 2.0F, 0.05, keep);
  EXPECT_EQ(s.parts, 2U);
  EXPECT_EQ(s.kept_parts, 2U);
  EXPECT_EQ(keep.size(), 250U);
}

TEST(MainParts, NonFinitePointsAndEmptyInputs) {
  std::vector<Eigen::Vector3f> points;
  add_row(points, {0, 0, 0}, 10, 0.1F);
  points.insert(points.begin() + 3, Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  std::vector<std::uint32_t> keep;
  EXPECT_EQ(keep_main_parts(points, 2.0F, 0.05, keep).dropped_points, 1U);
  EXPECT_EQ(keep.size(), 10U);
  EXPECT_EQ(std::count(keep.begin(), keep.end(), 3U), 0);
  EXPECT_EQ(keep_main_parts({}, 2.0F, 0.05, keep).parts, 0U);
  EXPECT_TRUE(keep.empty());
  const std::vector<Eigen::Vector3f> all_nan(4, Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()));
  EXPECT_EQ(keep_main_parts(all_nan, 2.0F, 0.05, keep).dropped_points, 4U);
  EXPECT_TRUE(keep.empty());
}

}  // namespace
}  // namespace flyco::geometry
