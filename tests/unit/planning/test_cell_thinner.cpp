// SPDX-License-Identifier: Apache-2.0
// One point per cell: the first point of each cell is kept, in order; every cell that holds a
// point keeps one; points that are not finite are dropped; a cell of 0 keeps them all; the
// table kept between calls answers a larger set after a smaller one; points beyond the grid's
// reach share its outermost cells.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "flyco/planning/cell_thinner.hpp"
#include "uniform_points.hpp"

namespace flyco::planning {
namespace {

using Cell = std::tuple<int, int, int>;
Cell cell_of(const Eigen::Vector3f& p, float cell) {
  return {int(std::floor(p.x() / cell)), int(std::floor(p.y() / cell)), int(std::floor(p.z() / cell))};
}

// The first point of each cell, in order, by a std::set.
std::vector<Eigen::Vector3f> first_of_each_cell(const std::vector<Eigen::Vector3f>& points, float cell) {
  std::set<Cell> seen;
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : points)
    if (seen.insert(cell_of(p, cell)).second) out.push_back(p);
  return out;
}

TEST(CellThinner, KeepsTheFirstPointOfEachCellInOrder) {
  CellThinner thinner(0.5F);
  std::vector<Eigen::Vector3f> out;
  for (const std::size_t n : {200U, 5000U, 40U}) {  // smaller, larger, smaller again: the table is reused
    const std::vector<Eigen::Vector3f> points = test::uniform_points(n, std::uint32_t(n), 3.0F);
    thinner.thin(points, out);
    const std::vector<Eigen::Vector3f> expected = first_of_each_cell(points, 0.5F);
    ASSERT_EQ(out.size(), expected.size()) << n << " points";
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], expected[i]) << i;
    if (n == 5000U) {
      EXPECT_LT(out.size(), n) << "cells hold several points, or the test shows nothing";
    }
  }
}

TEST(CellThinner, CellsEitherSideOfTheOriginAreApart) {
  CellThinner thinner(1.0F);
  std::vector<Eigen::Vector3f> out;
  thinner.thin(std::vector<Eigen::Vector3f>{{-0.1F, 0, 0}, {0.1F, 0, 0}, {0.9F, 0, 0}, {-0.9F, 0, 0}}, out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_FLOAT_EQ(out[0].x(), -0.1F);
  EXPECT_FLOAT_EQ(out[1].x(), 0.1F);
}

TEST(CellThinner, DropsPointsThatAreNotFiniteAndKeepsAllForNoCell) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {nan, 0, 0}, {0.01F, 0, 0}, {0, inf, 0}};
  std::vector<Eigen::Vector3f> out = {{9, 9, 9}};  // written over
  CellThinner(0.25F).thin(points, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0], Eigen::Vector3f::Zero());
  CellThinner(0.0F).thin(points, out);
  EXPECT_EQ(out.size(), 2U);
  CellThinner(0.25F).thin({}, out);
  EXPECT_TRUE(out.empty());
}

TEST(CellThinner, PointsFarBeyondTheGridShareItsOutermostCells) {
  // 1e30 m is finite but no cell index: such points fall on the outermost cells rather than
  // overflow the conversion (UBSan's float-cast-overflow).
  std::vector<Eigen::Vector3f> out;
  CellThinner(0.25F).thin(std::vector<Eigen::Vector3f>{{1e30F, 0, 0}, {2e30F, 0, 0}, {-1e30F, 0, 0}, {0, 0, 0}}, out);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_FLOAT_EQ(out[0].x(), 1e30F);
  EXPECT_FLOAT_EQ(out[1].x(), -1e30F);
  EXPECT_EQ(out[2], Eigen::Vector3f::Zero());
}

}  // namespace
}  // namespace flyco::planning
