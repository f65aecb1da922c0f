// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/planning/lbfgs.hpp"

namespace flyco::planning {
namespace {

struct Rosenbrock final : DifferentiableObjective {
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) override {
    double f = 0;
    g.setZero();
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
      const double a = x[i + 1] - x[i] * x[i], b = 1 - x[i];
      f += 100 * a * a + b * b;
      g[i] += -400 * a * x[i] - 2 * b;
      g[i + 1] += 200 * a;
    }
    return f;
  }
};

// Kinks at the minimum, like the Smooth-L1 penalties and the distance field: |x0 - 1| + 2 |x1 + 2|
// plus a small quadratic.
struct Kinked final : DifferentiableObjective {
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) override {
    g[0] = (x[0] > 1 ? 1.0 : -1.0) + 0.02 * x[0];
    g[1] = 2 * (x[1] > -2 ? 1.0 : -1.0) + 0.02 * x[1];
    return std::abs(x[0] - 1) + 2 * std::abs(x[1] + 2) + 0.01 * x.squaredNorm();
  }
};

TEST(Lbfgs, ConvergesOnRosenbrock) {
  Rosenbrock f;
  Lbfgs solver(10);
  Eigen::VectorXd x(10);
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = i % 2 == 0 ? -1.2 : 1.0;
  LbfgsOptions o;
  const LbfgsResult r = solver.minimise(f, x);
  EXPECT_NE(r.stop, LbfgsStop::kNotFinite);
  EXPECT_LT(r.cost, 1e-8) << to_string(r.stop) << " after " << r.iterations;
  EXPECT_LT((x - Eigen::VectorXd::Ones(10)).norm(), 1e-3);
  (void)o;
}

TEST(Lbfgs, GetsCloseOnAKinkedObjective) {
  Kinked f;
  Lbfgs solver(2);
  Eigen::VectorXd x(2);
  x << 7, 5;
  const LbfgsResult r = solver.minimise(f, x);
  EXPECT_NE(r.stop, LbfgsStop::kNotFinite);
  EXPECT_NEAR(x[0], 1, 1e-3) << to_string(r.stop);
  EXPECT_NEAR(x[1], -2, 1e-3);
}

}  // namespace
}  // namespace flyco::planning
