// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flyco::planning {

const char* to_string(LbfgsStop s) {
  switch (s) {
    case LbfgsStop::kConverged: return "converged";
    case LbfgsStop::kStalled: return "stalled";
    case LbfgsStop::kMaxIterations: return "max iterations";
    case LbfgsStop::kLineSearchFailed: return "line search failed";
    case LbfgsStop::kNotFinite: return "not finite";
  }
  return "?";
}

Lbfgs::Lbfgs(std::size_t max_variables, LbfgsOptions options) : options_(options) {
  const auto n = Eigen::Index(max_variables), m = Eigen::Index(options.memory);
  s_.setZero(n, m);
  y_.setZero(n, m);
  rho_.setZero(m);
  alpha_.setZero(m);
  g_.setZero(n);
  d_.setZero(n);
  x_trial_.setZero(n);
  g_trial_.setZero(n);
  y_scratch_.setZero(n);
}

LbfgsResult Lbfgs::minimise(DifferentiableObjective& f, Eigen::Ref<Eigen::VectorXd> x) {
  LbfgsResult r;
  const Eigen::Index n = x.size();
  auto g = g_.head(n), d = d_.head(n), xt = x_trial_.head(n), gt = g_trial_.head(n);
  double fx = f.evaluate(x, g);
  ++r.evaluations;
  r.cost = fx;
  if (!std::isfinite(fx) || !g.allFinite()) return r;
  std::size_t stored = 0, newest = 0;  // pairs in the ring, and the slot of the newest
  const auto m = options_.memory;
  for (;;) {
    if (g.lpNorm<Eigen::Infinity>() <= options_.gradient_tolerance * std::max(1.0, x.lpNorm<Eigen::Infinity>())) {
      r.stop = LbfgsStop::kConverged;
      return r;
    }
    if (r.iterations >= options_.max_iterations) {
      r.stop = LbfgsStop::kMaxIterations;
      return r;
    }
    // Two-loop recursion: d = -H g.
    d = -g;
    for (std::size_t k = 0; k < stored; ++k) {
      const auto j = Eigen::Index((newest + m - k) % m);
      alpha_[j] = rho_[j] * s_.col(j).head(n).dot(d);
      d -= alpha_[j] * y_.col(j).head(n);
    }
    if (stored > 0) {
      const auto j = Eigen::Index(newest);
      d *= s_.col(j).head(n).dot(y_.col(j).head(n)) / y_.col(j).head(n).squaredNorm();
    } else {
      d /= std::max(1.0, g.norm());  // a first step of unit length
    }
    for (std::size_t k = stored; k-- > 0;) {
      const auto j = Eigen::Index((newest + m - k) % m);
      const double beta = rho_[j] * y_.col(j).head(n).dot(d);
      d += (alpha_[j] - beta) * s_.col(j).head(n);
    }
    double slope = g.dot(d);
    if (!(slope < 0)) {  // not a descent direction (the curvature pairs went stale): restart
      stored = 0;
      d = -g / std::max(1.0, g.norm());
      slope = g.dot(d);
    }
    // Lewis-Overton: bisect between a step that fails Armijo (upper) and one that fails the
    // curvature condition (lower), doubling while no upper bound is known.
    double lo = 0, hi = std::numeric_limits<double>::infinity(), step = 1, ft = 0;
    bool accepted = false;
    for (std::size_t ls = 0; ls < options_.max_line_steps; ++ls) {
      xt = x + step * d;
      ft = f.evaluate(xt, gt);
      ++r.evaluations;
      if (!std::isfinite(ft) || ft > fx + options_.armijo * step * slope) {
        hi = step;
      } else if (gt.dot(d) < options_.wolfe * slope) {
        lo = step;
      } else {
        accepted = true;
        break;
      }
      step = std::isfinite(hi) ? 0.5 * (lo + hi) : 2 * step;
    }
    if (!accepted) {
      r.stop = LbfgsStop::kLineSearchFailed;
      return r;
    }
    ++r.iterations;
    // The new correction pair, kept only with positive curvature (so H stays positive definite).
    auto s_new = d, y_new = y_scratch_.head(n);  // d is not needed any more
    s_new = xt - x;
    y_new = gt - g;
    const double sy = s_new.dot(y_new);
    if (sy > 1e-12 * s_new.norm() * y_new.norm()) {
      const std::size_t slot = stored == 0 ? 0 : (newest + 1) % m;
      s_.col(Eigen::Index(slot)).head(n) = s_new;
      y_.col(Eigen::Index(slot)).head(n) = y_new;
      rho_[Eigen::Index(slot)] = 1.0 / sy;
      newest = slot;
      stored = std::min(stored + 1, m);
    }
    const double decrease = fx - ft;
    x = xt;
    g = gt;
    fx = ft;
    r.cost = fx;
    if (decrease <= options_.relative_decrease * std::max(1.0, std::abs(fx))) {
      r.stop = LbfgsStop::kStalled;
      return r;
    }
  }
}

}  // namespace flyco::planning
