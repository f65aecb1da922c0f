// SPDX-License-Identifier: Apache-2.0
// The local trajectory objective (paper, Eq. 19): its analytic gradient over the free waypoints
// and the virtual times against finite differences, with every penalty active; and the time
// diffeomorphism of Eq. 18.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flyco/planning/lbfgs.hpp"
#include "flyco/planning/trajectory_cost.hpp"

namespace flyco::planning {
namespace {

// A pillar: distance to the vertical segment x = 2, y = 0.3, with its gradient.
class Pillar final : public ClearanceField {
 public:
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    const Eigen::Vector3d d(p.x() - 2.0, p.y() - 0.3, 0.0);
    const double r = d.norm();
    gradient = r > 1e-9 ? Eigen::Vector3d(d / r) : Eigen::Vector3d::UnitX();
    return r;
  }
};

TEST(TrajectoryCost, TimeMapIsPositiveSmoothAndInvertible) {
  for (double tau : {-5.0, -1.0, -0.1, 0.0, 0.1, 1.0, 4.0}) {
    EXPECT_GT(time_of(tau), 0);
    EXPECT_NEAR(tau_of(time_of(tau)), tau, 1e-9);
    const double h = 1e-6;
    EXPECT_NEAR(time_derivative(tau), (time_of(tau + h) - time_of(tau - h)) / (2 * h), 1e-6);
  }
}

struct Problem {
  TrajectoryCost cost;
  Pillar pillar;
};

void build(Problem& s, const TrajectoryLimits& limits = TrajectoryLimits{}) {
  MincoSnap::BoundaryState head = MincoSnap::BoundaryState::Zero(), tail = MincoSnap::BoundaryState::Zero();
  head.row(0) << 0, 0, 2, -0.2, 0.1;
  head.row(1) << 0.5, 0, 0, 0, 0;
  std::vector<LocalPathPoint> path(4);
  path[0].q << 1.2, 0.1, 2.1, -0.1, 0.3;
  path[1].q << 2.1, 1.0, 2.3, -0.3, 0.9;  // a viewpoint near the pillar: fixed
  path[1].fixed = true;
  path[2].q << 3.4, 1.1, 2.0, -0.2, 1.4;
  path[3].q << 4.5, 1.0, 2.2, 0.0, 1.6;
  // Short durations: speed, acceleration, jerk and gimbal-rate limits are all broken.
  s.cost.setup(head, tail, path, {0.9, 1.1, 0.8, 1.0}, &s.pillar, limits, TrajectoryWeights{});
}

TEST(TrajectoryCost, GradientMatchesFiniteDifferencesWithEveryTermActive) {
  Problem s;
  build(s);
  const auto n = Eigen::Index(s.cost.variables());
  ASSERT_EQ(n, 5 * 2 + 4);  // two free waypoints (the last point is the end), four pieces
  Eigen::VectorXd x(n), g(n), scratch(n);
  s.cost.initial(x);
  const double j = s.cost.evaluate(x, g);
  ASSERT_TRUE(std::isfinite(j));
  const auto& t = s.cost.terms();
  EXPECT_GT(t.smoothness, 0);
  EXPECT_GT(t.dynamics, 0) << "the test should break the limits";
  EXPECT_GT(t.collision, 0) << "the test should pass inside the clearance";
  EXPECT_GT(t.spacing, 0);
  EXPECT_GT(t.timing, 0);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const double fd = (s.cost.evaluate(xp, scratch) - s.cost.evaluate(xm, scratch)) / (2 * h);
    EXPECT_NEAR(g[i], fd, 2e-5 * (1 + std::abs(fd))) << "variable " << i;
  }
}

TEST(TrajectoryCost, FixedViewpointsAreKeptExactly) {
  Problem s;
  build(s);
  Eigen::VectorXd x(Eigen::Index(s.cost.variables())), g(x.size());
  s.cost.initial(x);
  x.head(5).array() += 0.3;  // move the free waypoint before the viewpoint
  ASSERT_TRUE(std::isfinite(s.cost.evaluate(x, g)));
  const MincoSnap& traj = s.cost.trajectory();
  // The viewpoint is the end of piece 1.
  const MincoSnap::Row at = traj.evaluate(1, traj.durations()[1], 0);
  MincoSnap::Row expected;
  expected << 2.1, 1.0, 2.3, -0.3, 0.9;
  EXPECT_LT((at - expected).norm(), 1e-9);
}

TEST(TrajectoryCost, OptimisedTrajectoryKeepsTheLimitsTheViewpointAndTheClearance) {
  // The optimiser works to 95% of each limit, so the soft penalties leave the true limit kept.
  const TrajectoryLimits hard;
  TrajectoryLimits soft = hard;
  soft.max_speed *= 0.95;
  soft.max_acceleration *= 0.95;
  soft.max_jerk *= 0.95;
  soft.max_gimbal_rate *= 0.95;
  soft.clearance += 0.05;
  Problem s;
  build(s, soft);
  Eigen::VectorXd x(Eigen::Index(s.cost.variables())), g(x.size());
  s.cost.initial(x);
  const double before = s.cost.evaluate(x, g);
  Lbfgs solver(x.size());
  const LbfgsResult r = solver.minimise(s.cost, x);
  ASSERT_NE(r.stop, LbfgsStop::kNotFinite);
  ASSERT_NE(r.stop, LbfgsStop::kLineSearchFailed);
  EXPECT_LT(r.cost, before);
  EXPECT_LE(r.iterations, 100U);
  s.cost.evaluate(x, g);
  const MincoSnap& traj = s.cost.trajectory();
  double top_speed = 0, top_rate = 0, closest = 1e9;
  for (std::size_t i = 0; i < traj.pieces(); ++i)
    for (int k = 0; k <= 200; ++k) {
      const double t = traj.durations()[Eigen::Index(i)] * k / 200.0;
      const MincoSnap::Row v = traj.evaluate(i, t, 1), p = traj.evaluate(i, t, 0);
      top_speed = std::max(top_speed, v.head(3).norm());
      top_rate = std::max({top_rate, std::abs(v[3]), std::abs(v[4])});
      Eigen::Vector3d unused;
      closest = std::min(closest, s.pillar.distance(p.head(3).transpose(), unused));
    }
  std::printf("optimised in %zu iterations (%s): cost %.1f -> %.1f, %.2f s, top speed %.3f m/s, top gimbal rate %.1f deg/s, closest %.3f m\n",
              r.iterations, to_string(r.stop), before, r.cost, traj.total_duration(), top_speed, top_rate * 180 / M_PI, closest);
  EXPECT_LE(top_speed, hard.max_speed);
  EXPECT_LE(top_rate, hard.max_gimbal_rate);
  EXPECT_GE(closest, hard.clearance);
  MincoSnap::Row expected;
  expected << 2.1, 1.0, 2.3, -0.3, 0.9;
  EXPECT_LT((traj.evaluate(1, traj.durations()[1], 0) - expected).norm(), 1e-9);
}

}  // namespace
}  // namespace flyco::planning
