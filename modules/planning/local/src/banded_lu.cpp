// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/banded_lu.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::planning {

void BandedLu::reset(std::size_t n, std::size_t lower, std::size_t upper) {
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  width_ = lower + upper + 1;
  band_.assign(n * width_, 0.0);
}

void BandedLu::set_zero() { std::fill(band_.begin(), band_.end(), 0.0); }

bool BandedLu::factorise() {
  // Doolittle without pivoting: the multipliers overwrite the lower band, U the rest. Without
  // row exchanges no fill-in leaves the band.
  for (std::size_t k = 0; k < n_; ++k) {
    const double pivot = at(k, k);
    if (!(std::abs(pivot) > 1e-300)) return false;
    const std::size_t last_row = std::min(n_ - 1, k + lower_), last_col = std::min(n_ - 1, k + upper_);
    for (std::size_t i = k + 1; i <= last_row; ++i) {
      const double factor = at(i, k) / pivot;
      at(i, k) = factor;
      if (factor == 0.0) continue;
      for (std::size_t j = k + 1; j <= last_col; ++j) at(i, j) -= factor * at(k, j);
    }
  }
  return true;
}

void BandedLu::solve(Eigen::Ref<Eigen::MatrixXd> b) const {
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    for (std::size_t i = 0; i < n_; ++i) {  // L y = b, unit diagonal
      double s = b(Eigen::Index(i), c);
      for (std::size_t k = i > lower_ ? i - lower_ : 0; k < i; ++k) s -= at(i, k) * b(Eigen::Index(k), c);
      b(Eigen::Index(i), c) = s;
    }
    for (std::size_t i = n_; i-- > 0;) {  // U x = y
      double s = b(Eigen::Index(i), c);
      for (std::size_t j = i + 1; j <= std::min(n_ - 1, i + upper_); ++j) s -= at(i, j) * b(Eigen::Index(j), c);
      b(Eigen::Index(i), c) = s / at(i, i);
    }
  }
}

void BandedLu::solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const {
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    for (std::size_t i = 0; i < n_; ++i) {  // U^T z = b
      double s = b(Eigen::Index(i), c);
      for (std::size_t k = i > upper_ ? i - upper_ : 0; k < i; ++k) s -= at(k, i) * b(Eigen::Index(k), c);
      b(Eigen::Index(i), c) = s / at(i, i);
    }
    for (std::size_t i = n_; i-- > 0;) {  // L^T x = z
      double s = b(Eigen::Index(i), c);
      for (std::size_t j = i + 1; j <= std::min(n_ - 1, i + lower_); ++j) s -= at(j, i) * b(Eigen::Index(j), c);
      b(Eigen::Index(i), c) = s;
    }
  }
}

}  // namespace flyco::planning
