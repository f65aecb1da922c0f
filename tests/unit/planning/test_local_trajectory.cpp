// SPDX-License-Identifier: Apache-2.0
// The trajectory message the controller samples: stored from MINCO, it gives the same values and
// derivatives as MINCO itself, and it rests at the start and the end outside its time span.
#include <gtest/gtest.h>

#include <random>

#include "flyco/planning/local_trajectory.hpp"

namespace flyco::planning {
namespace {

TEST(LocalTrajectory, SamplesAsMincoDoesAndRestsOutsideItsSpan) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  MincoSnap::BoundaryState head = MincoSnap::BoundaryState::Zero(), tail = MincoSnap::BoundaryState::Zero();
  head.row(0) << 1, 2, 3, -0.2, 0.1;
  head.row(1) << 0.5, -0.2, 0.1, 0.05, 0.1;
  head.row(2) << 0.3, 0.1, 0, 0, 0;
  tail.row(0) << 6, 1, 2.5, -0.5, 1.0;
  const std::size_t pieces = 5;
  Eigen::MatrixXd points(pieces - 1, MincoSnap::kDim);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    points.row(i) << 1 + double(i + 1), 2 + u(rng), 3 + u(rng), -0.3 + 0.2 * u(rng), 0.5 * u(rng);
  Eigen::VectorXd durations(pieces);
  for (Eigen::Index i = 0; i < durations.size(); ++i) durations[i] = 1.0 + 0.5 * (u(rng) + 1);
  MincoSnap minco;
  minco.reset(head, tail, pieces);
  ASSERT_TRUE(minco.generate(points, durations));

  LocalTrajectory message;
  ASSERT_TRUE(store_trajectory(minco, std::chrono::seconds(3), message));
  EXPECT_EQ(message.mode, TrajectoryMode::kFollow);
  EXPECT_EQ(message.pieces, pieces);
  EXPECT_NEAR(message.total_duration(), minco.total_duration(), 1e-12);
  double start = 0;
  for (std::size_t i = 0; i < pieces; ++i) {
    for (double f : {0.0, 0.3, 0.77}) {
      const double t = f * durations[Eigen::Index(i)];
      const TrajectorySample s = sample_trajectory(message, start + t);
      const MincoSnap::Row p = minco.evaluate(i, t, 0), v = minco.evaluate(i, t, 1), a = minco.evaluate(i, t, 2);
      EXPECT_LT((s.position - p.head(3).transpose()).norm(), 1e-9);
      EXPECT_LT((s.velocity - v.head(3).transpose()).norm(), 1e-9);
      EXPECT_LT((s.acceleration - a.head(3).transpose()).norm(), 1e-9);
      EXPECT_LT((s.jerk - minco.evaluate(i, t, 3).head(3).transpose()).norm(), 1e-9);
      EXPECT_NEAR(s.pitch, p[3], 1e-9);
      EXPECT_NEAR(s.heading, p[4], 1e-9);
      EXPECT_NEAR(s.pitch_rate, v[3], 1e-9);
      EXPECT_NEAR(s.heading_rate, v[4], 1e-9);
      EXPECT_FALSE(s.finished);
    }
    start += durations[Eigen::Index(i)];
  }
  const TrajectorySample before = sample_trajectory(message, -1.0);
  EXPECT_LT((before.position - head.row(0).head(3).transpose()).norm(), 1e-9);
  const TrajectorySample after = sample_trajectory(message, start + 5);
  EXPECT_TRUE(after.finished);
  EXPECT_LT((after.position - tail.row(0).head(3).transpose()).norm(), 1e-9);
  EXPECT_EQ(after.velocity.norm(), 0.0);
  EXPECT_EQ(after.heading_rate, 0.0);

  // More pieces than the message holds is refused, not truncated.
  MincoSnap long_one;
  long_one.reset(head, tail, LocalTrajectory::kMaxPieces + 1);
  Eigen::MatrixXd many(LocalTrajectory::kMaxPieces, MincoSnap::kDim);
  for (Eigen::Index i = 0; i < many.rows(); ++i) many.row(i) << double(i), 0, 2, 0, 0;
  ASSERT_TRUE(long_one.generate(many, Eigen::VectorXd::Constant(LocalTrajectory::kMaxPieces + 1, 1.0)));
  EXPECT_FALSE(store_trajectory(long_one, std::chrono::seconds(0), message));
}

}  // namespace
}  // namespace flyco::planning
