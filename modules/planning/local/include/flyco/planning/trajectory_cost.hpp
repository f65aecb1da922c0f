// SPDX-License-Identifier: Apache-2.0
#pragma once
// The local trajectory's objective (paper, Eq. 19) over the free variables of Eqs. 17-18: the
// waypoints of the A*-refined local path (the viewpoints stay fixed, so the trajectory passes
// through every one) and one virtual time tau_i per piece, T_i = Theta(tau_i) > 0.
//
//   J = J_s (snap energy of the position) + w_t sum T_i
//     + w_d J_d (Smooth-L1 penalties on speed, acceleration, jerk and gimbal rates, sampled)
//     + w_c J_c (Smooth-L1 penalty on ESDF clearance below the drone radius, sampled)
//     + w_sc Cov(Q_w) + w_tc Cov(T).
//
// The paper names the last two "covariance regularisers" without formulas; here Cov(Q_w) is the
// summed squared second difference of the path points at the free waypoints (it is zero for
// evenly spaced points on a line, and grows with zig-zags) and Cov(T) the variance of the
// durations. evaluate() gives J and its exact gradient (checked against finite differences in
// the tests); after setup() it does not allocate.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flyco/planning/lbfgs.hpp"
#include "flyco/planning/minco_snap.hpp"

namespace flyco::planning {

// The distance field the clearance penalty reads (the mapping stage's ESDF in the runtime).
class ClearanceField {
 public:
  virtual ~ClearanceField() = default;
  // m to the nearest obstacle, and its gradient (unit length where the field is smooth).
  virtual double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const = 0;
};

struct TrajectoryLimits {
  double max_speed = 1.0;             // m/s (issue: speed <= 1 m/s)
  double max_acceleration = 2.0;      // m/s^2
  double max_jerk = 4.0;              // m/s^3
  double max_gimbal_rate = 20.0 * M_PI / 180.0;  // rad/s, pitch and yaw each
  double clearance = 0.55;            // m, the drone radius
};

struct TrajectoryWeights {  // paper, Implementation Details
  double time = 60, dynamics = 500, collision = 500, spacing = 60, timing = 80;
  double smooth_l1 = 0.01;  // the Smooth-L1 loss's quadratic zone: 1% over a limit, 1 cm of clearance
  int samples_per_piece = 16;
};

// Eq. 18 and its derivative.
double time_of(double tau);
double time_derivative(double tau);
double tau_of(double t);  // the inverse, for initial values

struct LocalPathPoint {
  MincoSnap::Row q;    // x, y, z (m), pitch, yaw (rad)
  bool fixed = false;  // a viewpoint: kept exactly
  std::int32_t source = -1;  // the global path point it stands for; -1 for an A* corner or a horizon cut
};

class TrajectoryCost final : public DifferentiableObjective {
 public:
  // Room for MincoSnap::kMaxPieces points, so setup() and evaluate() do not allocate.
  TrajectoryCost();
  // `points` are the path after the start (the head state's position); the last one is the end
  // of the horizon, where the trajectory arrives with the tail state. `durations` initial T_i.
  // At most MincoSnap::kMaxPieces points.
  void setup(const MincoSnap::BoundaryState& head, const MincoSnap::BoundaryState& tail,
             const std::vector<LocalPathPoint>& points, const std::vector<double>& durations,
             const ClearanceField* field, const TrajectoryLimits& limits, const TrajectoryWeights& weights);

  std::size_t variables() const { return 5 * free_.size() + pieces_; }
  // The starting variables: the free waypoints as given, tau from the initial durations.
  void initial(Eigen::Ref<Eigen::VectorXd> x) const;
  // J at x and its gradient; +infinity when the trajectory cannot be formed.
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> gradient) override;
  // The trajectory of the last evaluate().
  const MincoSnap& trajectory() const { return minco_; }
  // The limits the penalties aim for, changed between optimisations of the same problem.
  void set_limits(const TrajectoryLimits& limits) { limits_ = limits; }
  void set_weights(const TrajectoryWeights& weights) { weights_ = weights; }
  // After evaluate(): the same points with every duration multiplied by `factor`, the
  // trajectory regenerated. False if it could not be.
  bool stretch_time(double factor);

  struct Terms {
    double smoothness = 0, time = 0, dynamics = 0, collision = 0, spacing = 0, timing = 0;
  };
  const Terms& terms() const { return terms_; }  // unweighted, of the last evaluate()

 private:
  void decode(const Eigen::Ref<const Eigen::VectorXd>& x);

  MincoSnap minco_;
  MincoSnap::BoundaryState head_, tail_;
  std::vector<LocalPathPoint> path_;  // all points after the start (the last is the tail position)
  std::vector<std::size_t> free_;     // indices into path_ of the free waypoints (never the last)
  std::size_t pieces_ = 0;
  const ClearanceField* field_ = nullptr;
  TrajectoryLimits limits_;
  TrajectoryWeights weights_;
  std::vector<double> initial_durations_;
  MincoSnap::PointMatrix points_, grad_points_;
  MincoSnap::Coefficients grad_c_;
  MincoSnap::PieceVector durations_, grad_t_, grad_t_total_;
  Terms terms_;
};

}  // namespace flyco::planning
