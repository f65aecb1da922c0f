// SPDX-License-Identifier: Apache-2.0
// MINCO s = 4 (paper, Eqs. 13-15) and the banded solver under it: the trajectory meets its
// boundary states and points, is continuous up to the 6th derivative at every joint (the
// optimality condition of minimum snap with free interior derivatives), and the gradient carried
// back through the coefficient map matches finite differences.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "flyco/planning/banded_lu.hpp"
#include "flyco/planning/minco_snap.hpp"

namespace flyco::planning {
namespace {

TEST(BandedLu, SolvesLikeADenseLuBothWays) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::size_t n = 30, lower = 5, upper = 2;
  BandedLu band;
  band.reset(n, lower, upper);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(Eigen::Index(n), Eigen::Index(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = (i > lower ? i - lower : 0); j <= std::min(n - 1, i + upper); ++j) {
      const double v = (i == j) ? 8.0 + u(rng) : u(rng);
      band.at(i, j) = v;
      dense(Eigen::Index(i), Eigen::Index(j)) = v;
    }
  ASSERT_TRUE(band.factorise());
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(Eigen::Index(n), 3);
  Eigen::MatrixXd x = b, xt = b;
  band.solve(x);
  band.solve_transposed(xt);
  EXPECT_LT((dense * x - b).norm(), 1e-10);
  EXPECT_LT((dense.transpose() * xt - b).norm(), 1e-10);
}

struct Example {
  MincoSnap::BoundaryState head, tail;
  Eigen::MatrixXd points;
  Eigen::VectorXd durations;
};

Example example(std::size_t pieces, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2), t(0.6, 2.0);
  Example e;
  e.head.setZero();
  e.tail.setZero();
  for (int d = 0; d < MincoSnap::kDim; ++d) {
    e.head(0, d) = u(rng);
    e.head(1, d) = 0.3 * u(rng);
    e.tail(0, d) = u(rng) + 5;
    e.tail(1, d) = 0.2 * u(rng);
  }
  e.points.resize(Eigen::Index(pieces - 1), MincoSnap::kDim);
  for (Eigen::Index i = 0; i < e.points.rows(); ++i)
    for (int d = 0; d < MincoSnap::kDim; ++d) e.points(i, d) = u(rng) + double(i + 1);
  e.durations.resize(Eigen::Index(pieces));
  for (Eigen::Index i = 0; i < e.durations.size(); ++i) e.durations[i] = t(rng);
  return e;
}

TEST(MincoSnap, MeetsItsEndsAndPointsAndIsSmoothAtEveryJoint) {
  const std::size_t pieces = 6;
  const Example e = example(pieces, 1);
  MincoSnap minco;
  minco.reset(e.head, e.tail, pieces);
  ASSERT_TRUE(minco.generate(e.points, e.durations));
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((minco.evaluate(0, 0, k) - e.head.row(k)).norm(), 1e-8) << "head derivative " << k;
    EXPECT_LT((minco.evaluate(pieces - 1, e.durations[Eigen::Index(pieces - 1)], k) - e.tail.row(k)).norm(), 1e-7)
        << "tail derivative " << k;
  }
  for (std::size_t i = 0; i + 1 < pieces; ++i) {
    const double t = e.durations[Eigen::Index(i)];
    EXPECT_LT((minco.evaluate(i, t, 0) - e.points.row(Eigen::Index(i))).norm(), 1e-8);
    for (int k = 0; k < 7; ++k) {
      const auto left = minco.evaluate(i, t, k), right = minco.evaluate(i + 1, 0, k);
      EXPECT_LT((left - right).norm(), 1e-6 * (1 + left.norm())) << "joint " << i << " derivative " << k;
    }
  }
  EXPECT_GT(minco.snap_energy(), 0);
  EXPECT_NEAR(minco.total_duration(), e.durations.sum(), 1e-12);
  // A duration that is not positive is refused.
  Eigen::VectorXd bad = e.durations;
  bad[2] = 0;
  EXPECT_FALSE(minco.generate(e.points, bad));
}

// J = snap energy of the position + a smooth function of the coefficients (the squared value of
// every channel at each piece's middle, weighted) + a smooth function of the durations.
double cost(MincoSnap& minco, const Eigen::MatrixXd& q, const Eigen::VectorXd& t, Eigen::MatrixXd* gq, Eigen::VectorXd* gt) {
  EXPECT_TRUE(minco.generate(q, t));
  const std::size_t n = minco.pieces();
  double j = minco.snap_energy();
  Eigen::MatrixXd gc = Eigen::MatrixXd::Zero(minco.coefficients().rows(), MincoSnap::kDim);
  Eigen::VectorXd gtp = Eigen::VectorXd::Zero(Eigen::Index(n));
  minco.add_snap_energy_gradient(gc, gtp);
  for (std::size_t i = 0; i < n; ++i) {
    // The middle moves with T: s = T / 2, so the explicit T partial is p'(s) . dJ/dp / 2.
    const double s = 0.5 * t[Eigen::Index(i)];
    const MincoSnap::Row p = minco.evaluate(i, s, 0), v = minco.evaluate(i, s, 1);
    const double w = 0.3 + 0.1 * double(i);
    j += w * p.squaredNorm();
    for (int c = 0; c < MincoSnap::kCoefficients; ++c)
      gc.row(Eigen::Index(8 * i) + c) += 2 * w * std::pow(s, c) * p;
    gtp[Eigen::Index(i)] += 2 * w * p.dot(v) * 0.5;
    j += 0.7 * t[Eigen::Index(i)] * t[Eigen::Index(i)];
    gtp[Eigen::Index(i)] += 1.4 * t[Eigen::Index(i)];
  }
  if (gq != nullptr) {
    gq->resize(q.rows(), q.cols());
    gt->resize(t.size());
    minco.propagate(gc, gtp, *gq, *gt);
  }
  return j;
}

TEST(MincoSnap, GradientMatchesFiniteDifferences) {
  const std::size_t pieces = 5;
  const Example e = example(pieces, 7);
  MincoSnap minco;
  minco.reset(e.head, e.tail, pieces);
  Eigen::MatrixXd gq;
  Eigen::VectorXd gt;
  cost(minco, e.points, e.durations, &gq, &gt);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < e.points.rows(); ++i)
    for (Eigen::Index d = 0; d < e.points.cols(); ++d) {
      Eigen::MatrixXd qp = e.points, qm = e.points;
      qp(i, d) += h;
      qm(i, d) -= h;
      const double fd = (cost(minco, qp, e.durations, nullptr, nullptr) - cost(minco, qm, e.durations, nullptr, nullptr)) / (2 * h);
      EXPECT_NEAR(gq(i, d), fd, 1e-5 * (1 + std::abs(fd))) << "point " << i << " channel " << d;
    }
  for (Eigen::Index i = 0; i < e.durations.size(); ++i) {
    Eigen::VectorXd tp = e.durations, tm = e.durations;
    tp[i] += h;
    tm[i] -= h;
    const double fd = (cost(minco, e.points, tp, nullptr, nullptr) - cost(minco, e.points, tm, nullptr, nullptr)) / (2 * h);
    EXPECT_NEAR(gt[i], fd, 1e-5 * (1 + std::abs(fd))) << "duration " << i;
  }
}

}  // namespace
}  // namespace flyco::planning
