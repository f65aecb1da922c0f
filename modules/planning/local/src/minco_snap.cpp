// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/minco_snap.hpp"

#include <cassert>

#include <algorithm>
#include <array>
#include <cmath>

namespace flyco::planning {
namespace {

constexpr int kN = MincoSnap::kCoefficients;

// j! / (j - k)!: the factor t^j picks up when differentiated k times; tabulated, since the
// optimiser asks for it at every sample of every evaluation.
constexpr double falling_product(int j, int k) {
  double f = 1;
  for (int m = 0; m < k; ++m) f *= double(j - m);
  return f;
}
struct FallingTable {
  double v[kN][kN]{};
  constexpr FallingTable() {
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k <= j; ++k) v[j][k] = falling_product(j, k);
  }
};
constexpr FallingTable kFalling;
inline double falling(int j, int k) { return kFalling.v[j][k]; }

// The row of d^k/dt^k [1, t, ..., t^7] at t.
std::array<double, kN> basis(double t, int k) {
  std::array<double, kN> b{};
  double p = 1;
  for (int j = k; j < kN; ++j, p *= t) b[std::size_t(j)] = falling(j, k) * p;
  return b;
}

// Equation rows: the 4 head conditions, then 8 per joint, then the 4 tail conditions. Without
// pivoting the LU needs a non-zero diagonal all the way down, so each joint's rows come in the
// order that puts the largest derivative's coefficient on the diagonal first: continuity of the
// 4th, 5th and 6th derivatives (pivoting on c_{i,4}, c_{i,5}, c_{i,6}), the value p_i(T_i) = q_i
// (on c_{i,7}), then continuity of the 0th to 3rd derivatives (on the next piece's c_0..c_3).
// Both bandwidths are then 8.
constexpr std::size_t kLower = 8, kUpper = 8;

// The row of joint i's continuity of derivative k (0..6), and of its value condition.
constexpr std::size_t continuity_row(std::size_t joint, int k) {
  return kN * joint + (k >= 4 ? std::size_t(k) : std::size_t(8 + k));
}
constexpr std::size_t value_row(std::size_t joint) { return kN * joint + 7; }

// The weight of c_a . c_b in the integral of the squared snap over [0, t]: the 4th derivative
// is sum_{j>=4} falling(j,4) c_j t^(j-4), squared and integrated term by term.
double snap_weight(int a, int b, double t) {
  const int power = a + b - 7;
  return falling(a, 4) * falling(b, 4) * std::pow(t, power) / double(power);
}

}  // namespace

MincoSnap::MincoSnap() { system_.reserve(std::size_t(kN) * kMaxPieces, kLower, kUpper); }

void MincoSnap::reset(const BoundaryState& head, const BoundaryState& tail, std::size_t pieces) {
  assert(pieces <= kMaxPieces);
  pieces = std::min(pieces, kMaxPieces);
  head_ = head;
  tail_ = tail;
  pieces_ = pieces;
  system_.reset(std::size_t(kN) * pieces, kLower, kUpper);
  coefficients_.setZero(Eigen::Index(kN * pieces), kDim);
  durations_.setZero(Eigen::Index(pieces));
}

bool MincoSnap::generate(const Eigen::Ref<const Eigen::MatrixXd>& points, const Eigen::Ref<const Eigen::VectorXd>& durations) {
  const std::size_t k_pieces = pieces_;
  if (k_pieces == 0 || std::size_t(durations.size()) != k_pieces || std::size_t(points.rows()) + 1 != k_pieces) return false;
  for (Eigen::Index i = 0; i < durations.size(); ++i)
    if (!(durations[i] > 0) || !std::isfinite(durations[i])) return false;
  durations_ = durations;
  system_.set_zero();
  coefficients_.setZero();
  // Head: p_1^(k)(0) = head_k, i.e. k! c_{1,k}.
  for (int k = 0; k < 4; ++k) {
    system_.at(std::size_t(k), std::size_t(k)) = falling(k, k);
    coefficients_.row(k) = head_.row(k);
  }
  for (std::size_t i = 0; i + 1 < k_pieces; ++i) {
    const std::size_t c0 = kN * i;
    const double t = durations[Eigen::Index(i)];
    // p_i(T_i) = q_i.
    const auto value = basis(t, 0);
    for (int j = 0; j < kN; ++j) system_.at(value_row(i), c0 + std::size_t(j)) = value[std::size_t(j)];
    coefficients_.row(Eigen::Index(value_row(i))) = points.row(Eigen::Index(i));
    // p_i^(k)(T_i) - p_{i+1}^(k)(0) = 0 for k = 0..6: continuous up to the 6th derivative.
    for (int k = 0; k < 7; ++k) {
      const std::size_t r = continuity_row(i, k);
      const auto b = basis(t, k);
      for (int j = k; j < kN; ++j) system_.at(r, c0 + std::size_t(j)) = b[std::size_t(j)];
      system_.at(r, c0 + kN + std::size_t(k)) = -falling(k, k);
    }
  }
  // Tail: p_K^(k)(T_K) = tail_k.
  const std::size_t last = kN * (k_pieces - 1);
  for (int k = 0; k < 4; ++k) {
    const std::size_t r = kN * k_pieces - 4 + std::size_t(k);
    const auto b = basis(durations[Eigen::Index(k_pieces - 1)], k);
    for (int j = k; j < kN; ++j) system_.at(r, last + std::size_t(j)) = b[std::size_t(j)];
    coefficients_.row(Eigen::Index(r)) = tail_.row(k);
  }
  if (!system_.factorise()) return false;
  system_.solve(coefficients_);
  return coefficients_.allFinite();
}

double MincoSnap::falling_factor(int j, int k) { return j < k ? 0.0 : falling(j, k); }

void MincoSnap::evaluate_derivatives(std::size_t piece, double t, int count, Row* out, double* powers) const {
  double p[kN];
  p[0] = 1;
  for (int j = 1; j < kN; ++j) p[j] = p[j - 1] * t;
  for (int k = 0; k < count; ++k) {
    out[k].setZero();
    for (int j = k; j < kN; ++j) out[k] += falling(j, k) * p[j - k] * coefficients_.row(Eigen::Index(kN * piece) + j);
  }
  if (powers != nullptr)
    for (int j = 0; j < kN; ++j) powers[j] = p[j];
}

MincoSnap::Row MincoSnap::evaluate(std::size_t piece, double t, int derivative) const {
  const auto b = basis(t, derivative);
  Row out = Row::Zero();
  for (int j = derivative; j < kN; ++j) out += b[std::size_t(j)] * coefficients_.row(Eigen::Index(kN * piece) + j);
  return out;
}

double MincoSnap::snap_energy() const {
  double total = 0;
  for (std::size_t i = 0; i < pieces_; ++i) {
    const double t = durations_[Eigen::Index(i)];
    for (int a = 4; a < kN; ++a)
      for (int b = 4; b < kN; ++b)
        total += snap_weight(a, b, t) * coefficients_.row(Eigen::Index(kN * i) + a).head<3>().dot(
                                            coefficients_.row(Eigen::Index(kN * i) + b).head<3>());
  }
  return total;
}

void MincoSnap::add_snap_energy_gradient(Eigen::Ref<Eigen::MatrixXd> grad_coefficients,
                                         Eigen::Ref<Eigen::VectorXd> grad_durations) const {
  for (std::size_t i = 0; i < pieces_; ++i) {
    const double t = durations_[Eigen::Index(i)];
    for (int a = 4; a < kN; ++a)
      for (int b = 4; b < kN; ++b)
        grad_coefficients.row(Eigen::Index(kN * i) + a).head<3>() +=
            2.0 * snap_weight(a, b, t) * coefficients_.row(Eigen::Index(kN * i) + b).head<3>();
    // d/dT of the integral is the integrand at T.
    grad_durations[Eigen::Index(i)] += evaluate(i, t, 4).head<3>().squaredNorm();
  }
}

void MincoSnap::propagate(Eigen::Ref<Eigen::MatrixXd> grad_coefficients, const Eigen::Ref<const Eigen::VectorXd>& grad_durations,
                          Eigen::Ref<Eigen::MatrixXd> grad_points, Eigen::Ref<Eigen::VectorXd> grad_durations_total) const {
  // lambda = M^-T dJ/dc, in place.
  system_.solve_transposed(grad_coefficients);
  const auto& lambda = grad_coefficients;  // a view: binding it to a MatrixXd would copy
  grad_durations_total = grad_durations;
  for (std::size_t i = 0; i + 1 < pieces_; ++i) {
    grad_points.row(Eigen::Index(i)) = lambda.row(Eigen::Index(value_row(i)));
    // Rows of piece i's end that hold T_i: the value row (derivative 0) and the continuity rows
    // (derivatives 0..6); d/dT of the k-th derivative row is the (k+1)-th derivative.
    const double t = durations_[Eigen::Index(i)];
    double g = -lambda.row(Eigen::Index(value_row(i))).dot(evaluate(i, t, 1));
    for (int k = 0; k < 7; ++k) g -= lambda.row(Eigen::Index(continuity_row(i, k))).dot(evaluate(i, t, k + 1));
    grad_durations_total[Eigen::Index(i)] += g;
  }
  const std::size_t last = pieces_ - 1;
  const double t = durations_[Eigen::Index(last)];
  double g = 0;
  for (int k = 0; k < 4; ++k) g -= lambda.row(Eigen::Index(kN * pieces_ - 4) + k).dot(evaluate(last, t, k + 1));
  grad_durations_total[Eigen::Index(last)] += g;
}

}  // namespace flyco::planning
