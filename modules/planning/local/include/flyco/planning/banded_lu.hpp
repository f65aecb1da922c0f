// SPDX-License-Identifier: Apache-2.0
#pragma once
// LU factorisation of a square banded matrix without pivoting, and solves with it and with its
// transpose. MINCO's coefficient system (paper, Eq. 15) is banded and, for positive durations,
// solvable without pivoting; a dense LU would cost O(n^3) per optimiser iteration instead of
// O(n * lower * upper). Storage is allocated in reserve() (or the first reset() that needs more)
// and reused: no allocation per reset or solve.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace flyco::planning {

class BandedLu {
 public:
  // Room for an n x n matrix with the same band, so that later resets do not allocate.
  void reserve(std::size_t n, std::size_t lower, std::size_t upper) { band_.reserve(n * (lower + upper + 1)); }
  // An n x n matrix with `lower` sub- and `upper` super-diagonals, all zero.
  void reset(std::size_t n, std::size_t lower, std::size_t upper);
  void set_zero();
  std::size_t size() const { return n_; }

  // Entry (row, col); must lie within the band.
  double& at(std::size_t row, std::size_t col) { return band_[row * width_ + (col + lower_ - row)]; }
  double at(std::size_t row, std::size_t col) const { return band_[row * width_ + (col + lower_ - row)]; }

  // In place; false if a pivot is (near) zero.
  bool factorise();
  // Solves A X = B, or A^T X = B, for every column of b, in place (after factorise()).
  void solve(Eigen::Ref<Eigen::MatrixXd> b) const;
  void solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const;

 private:
  std::size_t n_ = 0, lower_ = 0, upper_ = 0, width_ = 0;
  std::vector<double> band_;  // row-major, width lower + upper + 1
};

}  // namespace flyco::planning
