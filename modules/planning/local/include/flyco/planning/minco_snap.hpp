// SPDX-License-Identifier: Apache-2.0
#pragma once
// MINCO for s = 4 (paper, Eqs. 13-15; Wang et al., "Geometrically constrained trajectory
// optimization for multicopters", 2022): the minimum-snap piecewise polynomial of degree 7
// through given interior points in given times, with position, velocity, acceleration and jerk
// fixed at both ends, as a differentiable map (points, durations) -> coefficients. Each of the
// kDim channels (x, y, z, gimbal pitch, yaw) is interpolated the same way.
//
// The coefficients solve one banded linear system M(T) c = b(q). A cost J(c, T) is optimised
// over (q, T) with its gradient carried back through that map: with lambda = M^-T dJ/dc,
// dJ/dq_i is lambda's row of the equation p_i(T_i) = q_i, and the durations get
// -lambda^T (dM/dT_i) c on top of their explicit partials (propagate()).
//
// Storage for up to kMaxPieces pieces is part of the object (fixed-capacity Eigen matrices) and
// the banded system's is reserved at construction: reset(), generate() and the gradient calls
// do not allocate.
#include <Eigen/Core>
#include <cstddef>

#include "flyco/planning/banded_lu.hpp"

namespace flyco::planning {

class MincoSnap {
 public:
  static constexpr int kCoefficients = 8;  // degree 7
  static constexpr int kDim = 5;           // x, y, z, pitch, yaw
  static constexpr std::size_t kMaxPieces = 64;
  using Row = Eigen::Matrix<double, 1, kDim>;
  // Up to 8 kMaxPieces rows of kDim, and up to kMaxPieces durations, stored in place.
  using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, kDim, Eigen::ColMajor, kCoefficients * int(kMaxPieces), kDim>;
  using PieceVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, int(kMaxPieces), 1>;
  using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, kDim, Eigen::ColMajor, int(kMaxPieces), kDim>;

  MincoSnap();
  using BoundaryState = Eigen::Matrix<double, 4, kDim>;  // rows: value, 1st, 2nd, 3rd derivative

  // `pieces` at most kMaxPieces.
  void reset(const BoundaryState& head, const BoundaryState& tail, std::size_t pieces);
  std::size_t pieces() const { return pieces_; }

  // `points`: (pieces - 1) x kDim interior points; `durations`: pieces, all > 0. False when the
  // system is singular (a duration not positive).
  bool generate(const Eigen::Ref<const Eigen::MatrixXd>& points, const Eigen::Ref<const Eigen::VectorXd>& durations);

  // Rows 8 i .. 8 i + 7 are piece i's coefficients of t^0 .. t^7.
  const Coefficients& coefficients() const { return coefficients_; }
  const PieceVector& durations() const { return durations_; }
  double total_duration() const { return durations_.sum(); }

  // The `derivative`-th derivative (0..7) of piece i at t in [0, T_i].
  Row evaluate(std::size_t piece, double t, int derivative) const;
  // Derivatives 0 .. count-1 at once (one set of powers of t), and those powers.
  void evaluate_derivatives(std::size_t piece, double t, int count, Row* out, double* powers = nullptr) const;
  // j! / (j - k)! for j, k in 0..7 (zero for j < k): the factor t^j gets, differentiated k times.
  static double falling_factor(int j, int k);

  // Integral of the squared snap of the position channels (x, y, z; Eq. 16's J_s).
  double snap_energy() const;
  // Adds its partials with respect to the coefficients and the durations.
  void add_snap_energy_gradient(Eigen::Ref<Eigen::MatrixXd> grad_coefficients, Eigen::Ref<Eigen::VectorXd> grad_durations) const;

  // From partials dJ/dc (8 pieces x kDim) and explicit dJ/dT to the gradient over the free
  // variables: dJ/dq ((pieces - 1) x kDim) and the total dJ/dT. `grad_coefficients` is used as
  // scratch.
  void propagate(Eigen::Ref<Eigen::MatrixXd> grad_coefficients, const Eigen::Ref<const Eigen::VectorXd>& grad_durations,
                 Eigen::Ref<Eigen::MatrixXd> grad_points, Eigen::Ref<Eigen::VectorXd> grad_durations_total) const;

 private:
  BoundaryState head_ = BoundaryState::Zero(), tail_ = BoundaryState::Zero();
  std::size_t pieces_ = 0;
  BandedLu system_;
  Coefficients coefficients_;
  PieceVector durations_;
};

}  // namespace flyco::planning
