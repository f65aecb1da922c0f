// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/trajectory_cost.hpp"

#include <cmath>
#include <limits>

namespace flyco::planning {
namespace {

constexpr int kN = MincoSnap::kCoefficients;

// Smooth L1 of a violation v > 0: quadratic below mu, linear above, continuous slope.
double smooth_l1(double v, double mu, double& slope) {
  if (v < mu) {
    slope = v / mu;
    return 0.5 * v * v / mu;
  }
  slope = 1;
  return v - 0.5 * mu;
}

}  // namespace

double time_of(double tau) { return tau >= 0 ? 1 + tau + 0.5 * tau * tau : 2.0 / (2 - 2 * tau + tau * tau); }

double time_derivative(double tau) {
  if (tau >= 0) return 1 + tau;
  const double den = 2 - 2 * tau + tau * tau;
  return 4 * (1 - tau) / (den * den);
}

double tau_of(double t) { return t >= 1 ? -1 + std::sqrt(2 * t - 1) : 1 - std::sqrt(2 / t - 1); }

TrajectoryCost::TrajectoryCost() {
  path_.reserve(MincoSnap::kMaxPieces);
  free_.reserve(MincoSnap::kMaxPieces);
  initial_durations_.reserve(MincoSnap::kMaxPieces);
}

void TrajectoryCost::setup(const MincoSnap::BoundaryState& head, const MincoSnap::BoundaryState& tail,
                           const std::vector<LocalPathPoint>& points, const std::vector<double>& durations,
                           const ClearanceField* field, const TrajectoryLimits& limits, const TrajectoryWeights& weights) {
  head_ = head;
  tail_ = tail;
  path_ = points;
  pieces_ = points.size();
  field_ = field;
  limits_ = limits;
  weights_ = weights;
  initial_durations_ = durations;
  if (pieces_ > 0) tail_.row(0) = path_.back().q;  // the horizon's end is where the tail state is
  free_.clear();
  for (std::size_t i = 0; i + 1 < pieces_; ++i)
    if (!path_[i].fixed) free_.push_back(i);
  minco_.reset(head_, tail_, pieces_);
  points_.setZero(Eigen::Index(pieces_ > 0 ? pieces_ - 1 : 0), MincoSnap::kDim);
  grad_points_.setZero(points_.rows(), MincoSnap::kDim);
  grad_c_.setZero(Eigen::Index(kN * pieces_), MincoSnap::kDim);
  durations_.setZero(Eigen::Index(pieces_));
  grad_t_.setZero(Eigen::Index(pieces_));
  grad_t_total_.setZero(Eigen::Index(pieces_));
}

bool TrajectoryCost::stretch_time(double factor) {
  if (!(factor > 0) || pieces_ == 0) return false;
  durations_ *= factor;
  return minco_.generate(points_, durations_);
}

void TrajectoryCost::initial(Eigen::Ref<Eigen::VectorXd> x) const {
  for (std::size_t k = 0; k < free_.size(); ++k) x.segment(Eigen::Index(5 * k), 5) = path_[free_[k]].q.transpose();
  for (std::size_t i = 0; i < pieces_; ++i) x[Eigen::Index(5 * free_.size() + i)] = tau_of(initial_durations_[i]);
}

void TrajectoryCost::decode(const Eigen::Ref<const Eigen::VectorXd>& x) {
  for (std::size_t i = 0; i + 1 < pieces_; ++i) points_.row(Eigen::Index(i)) = path_[i].q;
  for (std::size_t k = 0; k < free_.size(); ++k)
    points_.row(Eigen::Index(free_[k])) = x.segment(Eigen::Index(5 * k), 5).transpose();
  for (std::size_t i = 0; i < pieces_; ++i) durations_[Eigen::Index(i)] = time_of(x[Eigen::Index(5 * free_.size() + i)]);
}

double TrajectoryCost::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> gradient) {
  gradient.setZero();
  terms_ = {};
  if (pieces_ == 0) return 0;
  decode(x);
  if (!minco_.generate(points_, durations_)) return std::numeric_limits<double>::infinity();
  grad_c_.setZero();
  grad_t_.setZero();
  const TrajectoryWeights& w = weights_;

  // Smoothness and time.
  terms_.smoothness = minco_.snap_energy();
  minco_.add_snap_energy_gradient(grad_c_, grad_t_);
  terms_.time = durations_.sum();
  grad_t_.array() += w.time;

  // Sampled penalties, trapezoidal in time. A sample at t = alpha T_i moves with T_i, hence
  // the alpha z^(k+1) term in the duration's partial.
  const int n = w.samples_per_piece;
  for (std::size_t i = 0; i < pieces_; ++i) {
    const double ti = durations_[Eigen::Index(i)], dt = ti / n;
    for (int j = 0; j <= n; ++j) {
      const double alpha = double(j) / n, t = alpha * ti, omega = (j == 0 || j == n) ? 0.5 : 1.0;
      MincoSnap::Row z[5];
      double powers[kN];
      minco_.evaluate_derivatives(i, t, 5, z, powers);
      // One penalty on derivative k with violation v and dv/dz_k.
      auto penalise = [&](double weight, double& term, int k, double v, const MincoSnap::Row& dv) {
        if (!(v > 0)) return;
        double slope = 0;
        const double loss = smooth_l1(v, w.smooth_l1, slope);
        term += omega * dt * loss;
        const double scale = weight * omega * dt * slope;
        for (int m = k; m < kN; ++m)
          grad_c_.row(Eigen::Index(kN * i) + m) += scale * MincoSnap::falling_factor(m, k) * powers[m - k] * dv;
        grad_t_[Eigen::Index(i)] += weight * omega * loss / n + scale * alpha * dv.dot(z[k + 1]);
      };
      MincoSnap::Row dv = MincoSnap::Row::Zero();
      const double limit[3] = {limits_.max_speed, limits_.max_acceleration, limits_.max_jerk};
      // Violations relative to the limit (|v|^2 / limit^2 - 1), so that the Smooth-L1 zone and
      // the weight mean the same for every limit whatever its units.
      for (int k = 1; k <= 3; ++k) {
        const double inv = 1.0 / (limit[k - 1] * limit[k - 1]);
        dv.setZero();
        dv.head(3) = 2 * inv * z[k].head(3);
        penalise(w.dynamics, terms_.dynamics, k, inv * z[k].head(3).squaredNorm() - 1, dv);
      }
      const double inv_rate = 1.0 / (limits_.max_gimbal_rate * limits_.max_gimbal_rate);
      for (int channel = 3; channel < 5; ++channel) {
        dv.setZero();
        dv[channel] = 2 * inv_rate * z[1][channel];
        penalise(w.dynamics, terms_.dynamics, 1, inv_rate * z[1][channel] * z[1][channel] - 1, dv);
      }
      if (field_ != nullptr) {
        Eigen::Vector3d g;
        const double d = field_->distance(z[0].head(3).transpose(), g);
        dv.setZero();
        dv.head(3) = -g.transpose();
        penalise(w.collision, terms_.collision, 0, limits_.clearance - d, dv);
      }
    }
  }

  // Cov(T): the durations' variance, leaving out the first piece. That one starts wherever the
  // drone happens to be and shrinks as it flies towards the next point; pulling it towards the
  // others' length would push the arrival back at every replan, and the drone would approach
  // the point forever (replans at 20 Hz make that visible at once).
  if (pieces_ >= 3) {
    const auto rest = durations_.tail(Eigen::Index(pieces_ - 1));
    const double mean = rest.mean();
    terms_.timing = (rest.array() - mean).square().mean();
    grad_t_.tail(rest.size()).array() += w.timing * 2.0 / double(rest.size()) * (rest.array() - mean);
  }

  // Through the coefficient map to the points and the durations.
  minco_.propagate(grad_c_, grad_t_, grad_points_, grad_t_total_);

  // Cov(Q_w): squared second differences of the positions along the path points to the end;
  // like Cov(T), not the drone's own position, which is wherever the last cycle left it.
  const std::size_t count = pieces_ + 1;  // the start and every path point
  auto position = [&](std::size_t s) -> Eigen::Vector3d {
    if (s == 0) return head_.row(0).head(3).transpose();
    if (s < pieces_) return points_.row(Eigen::Index(s - 1)).head(3).transpose();
    return tail_.row(0).head(3).transpose();
  };
  for (std::size_t s = 2; s + 1 < count; ++s) {
    const Eigen::Vector3d d = position(s - 1) - 2 * position(s) + position(s + 1);
    terms_.spacing += d.squaredNorm();
    // Point s is points_ row s - 1; only rows below pieces_ - 1 exist (the last is the tail).
    for (const auto& [index, factor] : {std::pair<std::size_t, double>{s - 1, 2.0}, {s, -4.0}, {s + 1, 2.0}})
      if (index >= 1 && index < pieces_) grad_points_.row(Eigen::Index(index - 1)).head(3) += w.spacing * factor * d.transpose();
  }

  for (std::size_t k = 0; k < free_.size(); ++k)
    gradient.segment(Eigen::Index(5 * k), 5) = grad_points_.row(Eigen::Index(free_[k])).transpose();
  for (std::size_t i = 0; i < pieces_; ++i)
    gradient[Eigen::Index(5 * free_.size() + i)] =
        grad_t_total_[Eigen::Index(i)] * time_derivative(x[Eigen::Index(5 * free_.size() + i)]);
  return terms_.smoothness + w.time * terms_.time + w.dynamics * terms_.dynamics + w.collision * terms_.collision +
         w.spacing * terms_.spacing + w.timing * terms_.timing;
}

}  // namespace flyco::planning
