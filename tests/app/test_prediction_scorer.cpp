// SPDX-License-Identifier: Apache-2.0
// The report's prediction score: the share of true-surface points that the predicted
// surface's triangles come within the tolerance of.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "prediction_scorer.hpp"

namespace flyco::sim_app {
namespace {

// A 4 m x 4 m wall in the plane x = 0, sampled every 0.1 m (41 x 41 points).
std::vector<Eigen::Vector3f> wall_points() {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i <= 40; ++i)
    for (int k = 0; k <= 40; ++k) points.emplace_back(0.0F, 0.1F * float(i), 0.1F * float(k));
  return points;
}

// Two triangles spanning y in [0, width], z in [0, 4], standing `offset` m off the wall.
planning::SurfaceMesh panel(float width, float offset) {
  planning::SurfaceMesh m;
  m.vertices = {{offset, 0, 0}, {offset, width, 0}, {offset, width, 4}, {offset, 0, 4}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(PredictionScorer, AWholeWallOfTwoTrianglesScoresFullThoughItsVerticesAreMetresApart) {
  const PredictionScorer scorer(wall_points());
  EXPECT_DOUBLE_EQ(scorer.score(panel(4.0F, 0.0F)), 1.0) << "every true point lies on a triangle, none near a vertex";
  EXPECT_DOUBLE_EQ(scorer.score(panel(4.0F, 0.2F)), 1.0) << "0.2 m off the wall is within the 0.3 m tolerance";
  EXPECT_DOUBLE_EQ(scorer.score(panel(4.0F, 0.4F)), 0.0) << "0.4 m off is beyond it";
}

TEST(PredictionScorer, APanelOverPartOfTheWallScoresThePartItReaches) {
  const PredictionScorer scorer(wall_points(), 0.25);
  // y <= 2 m: 21 of the 41 columns, plus the columns at 2.1 and 2.2 m, within 0.25 m of its edge.
  EXPECT_NEAR(scorer.score(panel(2.0F, 0.0F)), 23.0 / 41.0, 1e-9);
  const PredictionScorer strict(wall_points(), 0.05);
  EXPECT_NEAR(strict.score(panel(2.0F, 0.0F)), 21.0 / 41.0, 1e-9) << "a tighter tolerance reaches only the panel's own columns";
}

TEST(PredictionScorer, NoPredictionOrNoTruthScoresZeroAndNonFiniteTruthIsDropped) {
  EXPECT_DOUBLE_EQ(PredictionScorer(wall_points()).score({}), 0.0);
  EXPECT_DOUBLE_EQ(PredictionScorer({}).score(panel(4.0F, 0.0F)), 0.0);
  std::vector<Eigen::Vector3f> with_nan = wall_points();
  with_nan.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F);
  const PredictionScorer scorer(with_nan);
  EXPECT_EQ(scorer.truth().size(), 41U * 41U);
  EXPECT_DOUBLE_EQ(scorer.score(panel(4.0F, 0.0F)), 1.0);
}

}  // namespace
}  // namespace flyco::sim_app
