// SPDX-License-Identifier: Apache-2.0
#pragma once
// Limited-memory BFGS (Liu and Nocedal, 1989) with the weak-Wolfe bisection line search of Lewis
// and Overton (2013), for the local trajectory's objective (paper, Eq. 19).
//
// Written here instead of taking Debian's liblbfgs for two reasons, both measured in
// tests/bench/bench_local_planner: liblbfgs allocates its history on every call (this runs at
// 20 Hz on a real-time thread, which must not allocate after start-up), and its default
// More-Thuente line search assumes a smooth objective, while Eq. 19's Smooth-L1 penalties and
// the distance field have kinks; the Lewis-Overton search only asks for weak Wolfe conditions
// and is meant for exactly that. All buffers are sized at construction.
#include <Eigen/Core>
#include <cstddef>

namespace flyco::planning {

class DifferentiableObjective {
 public:
  virtual ~DifferentiableObjective() = default;
  // f(x), writing its gradient; +infinity where f is not defined.
  virtual double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> gradient) = 0;
};

struct LbfgsOptions {
  std::size_t memory = 8;             // correction pairs kept
  std::size_t max_iterations = 100;   // paper, Implementation Details
  double gradient_tolerance = 1e-5;   // stop when |g|_inf <= tol * max(1, |x|_inf) (paper: 1e-5)
  double relative_decrease = 1e-9;    // or when f falls by less than this, relatively, over an iteration
  std::size_t max_line_steps = 40;
  double armijo = 1e-4, wolfe = 0.9;  // the weak Wolfe constants c1, c2
};

enum class LbfgsStop { kConverged, kStalled, kMaxIterations, kLineSearchFailed, kNotFinite };
const char* to_string(LbfgsStop s);

struct LbfgsResult {
  LbfgsStop stop = LbfgsStop::kNotFinite;
  std::size_t iterations = 0, evaluations = 0;
  double cost = 0;
};

class Lbfgs {
 public:
  Lbfgs(std::size_t max_variables, LbfgsOptions options = {});

  // Minimises from x (updated in place). x.size() <= max_variables.
  LbfgsResult minimise(DifferentiableObjective& f, Eigen::Ref<Eigen::VectorXd> x);

 private:
  LbfgsOptions options_;
  Eigen::MatrixXd s_, y_;  // columns: correction pairs, in a ring
  Eigen::VectorXd rho_, alpha_, g_, d_, x_trial_, g_trial_, y_scratch_;
};

}  // namespace flyco::planning
