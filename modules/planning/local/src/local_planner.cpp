// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/local_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flyco::planning {
namespace {

std::string where(const Eigen::Vector3d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

LocalPathPoint make_point(const Eigen::Vector3d& p, double pitch, double yaw, bool fixed) {
  LocalPathPoint out;
  out.q << p.x(), p.y(), p.z(), pitch, yaw;
  out.fixed = fixed;
  return out;
}

}  // namespace

LocalPlanner::LocalPlanner(LocalPlannerConfig config)
    : config_(config), astar_(config.astar), lbfgs_(6 * config.max_points, config.lbfgs) {
  points_.reserve(config.max_points);
  durations_.reserve(config.max_points);
  detour_.reserve(config.max_points);
  x_.setZero(Eigen::Index(6 * config.max_points));
  gradient_.setZero(x_.size());
}

platform::Status LocalPlanner::plan(const LocalState& s, const GlobalPath& path, std::size_t from, const LocalPlannerMap& map) {
  stats_ = {};
  points_.clear();
  durations_.clear();
  const bool finite = s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite() &&
                      std::isfinite(s.pitch) && std::isfinite(s.yaw) && std::isfinite(s.pitch_rate) && std::isfinite(s.yaw_rate);
  if (!finite) return platform::Status::error("local planner: the drone state is not finite");
  if (from >= path.count) return platform::Status::error("local planner: no path left (point " + std::to_string(from) +
                                                         " of " + std::to_string(path.count) + ")");
  // The part of the path within the horizon, yaw unwrapped from the current heading so that the
  // trajectory never turns the long way round. Each leg that is not free gets A*'s corners.
  double yaw_ref = s.yaw;
  auto unwrap = [&](double yaw) {
    yaw_ref += std::remainder(yaw - yaw_ref, 2 * M_PI);
    return yaw_ref;
  };
  Eigen::Vector3d at = s.position;
  double at_pitch = s.pitch, at_yaw = s.yaw, travelled = 0;
  for (std::size_t k = from; k < path.count && travelled < config_.horizon; ++k) {
    const GlobalPathPoint& g = path.points[k];
    Eigen::Vector3d q(g.x, g.y, g.z);
    double pitch = g.pitch, yaw = unwrap(g.yaw);
    if (!q.allFinite() || !std::isfinite(pitch) || !std::isfinite(yaw))
      return platform::Status::error("local planner: path point " + std::to_string(k) + " is not finite");
    bool fixed = g.viewpoint >= 0;
    const double leg = (q - at).norm();
    if (leg < 1e-3) continue;  // already there
    if (travelled + leg > config_.horizon) {  // cut at the horizon: a free end point
      const double f = (config_.horizon - travelled) / leg;
      q = at + f * (q - at);
      pitch = at_pitch + f * (pitch - at_pitch);
      yaw = at_yaw + f * (yaw - at_yaw);
      fixed = false;
    }
    if (!astar_.segment_free(map, at.cast<float>(), q.cast<float>())) {
      if (auto status = astar_.search(map, at.cast<float>(), q.cast<float>(), detour_); !status.is_ok())
        return platform::Status::error("local planner: " + status.message());
      ++stats_.astar_legs;
      for (std::size_t c = 1; c + 1 < detour_.size(); ++c) {
        const double f = double(c) / double(detour_.size() - 1);
        if (points_.size() >= config_.max_points) break;
        points_.push_back(make_point(detour_[c].cast<double>(), at_pitch + f * (pitch - at_pitch), at_yaw + f * (yaw - at_yaw), false));
      }
    }
    if (points_.size() >= config_.max_points)
      return platform::Status::error("local planner: more than " + std::to_string(config_.max_points) + " points in the horizon");
    points_.push_back(make_point(q, pitch, yaw, fixed));
    travelled += leg;
    at = q;
    at_pitch = pitch;
    at_yaw = yaw;
  }
  if (points_.empty()) return platform::Status::error("local planner: the drone is at the end of the path");
  stats_.points = points_.size();
  for (const auto& p : points_) stats_.viewpoints += p.fixed ? 1 : 0;

  // Initial durations: each leg at 80% of the speed and gimbal-rate limits.
  const TrajectoryLimits& hard = config_.limits;
  MincoSnap::Row previous;
  previous << s.position.x(), s.position.y(), s.position.z(), s.pitch, s.yaw;
  for (const auto& p : points_) {
    const double travel = (p.q.head(3) - previous.head(3)).norm() / (0.8 * hard.max_speed);
    const double turn = (p.q.tail(2) - previous.tail(2)).cwiseAbs().maxCoeff() / (0.8 * hard.max_gimbal_rate);
    durations_.push_back(std::max({travel, turn, 0.3}));
    previous = p.q;
  }
  MincoSnap::BoundaryState head = MincoSnap::BoundaryState::Zero(), tail = MincoSnap::BoundaryState::Zero();
  head.row(0) << s.position.x(), s.position.y(), s.position.z(), s.pitch, s.yaw;
  head.row(1) << s.velocity.x(), s.velocity.y(), s.velocity.z(), s.pitch_rate, s.yaw_rate;
  head.row(2) << s.acceleration.x(), s.acceleration.y(), s.acceleration.z(), 0, 0;
  TrajectoryLimits soft = hard;
  soft.max_speed *= config_.optimise_to;
  soft.max_acceleration *= config_.optimise_to;
  soft.max_jerk *= config_.optimise_to;
  soft.max_gimbal_rate *= config_.optimise_to;
  soft.clearance += config_.clearance_margin;
  cost_.setup(head, tail, points_, durations_, &map, soft, config_.weights);
  const auto n = Eigen::Index(cost_.variables());
  auto x = x_.head(n);
  cost_.initial(x);
  stats_.optimiser = lbfgs_.minimise(cost_, x);
  if (stats_.optimiser.stop == LbfgsStop::kNotFinite || !std::isfinite(cost_.evaluate(x, gradient_.head(n))))
    return platform::Status::error("local planner: the optimiser found no finite trajectory");
  return check(map);
}

platform::Status LocalPlanner::check(const LocalPlannerMap& map) {
  const MincoSnap& traj = cost_.trajectory();
  const TrajectoryLimits& hard = config_.limits;
  stats_.min_clearance = 1e9;
  const int n = config_.check_samples_per_piece;
  for (std::size_t i = 0; i < traj.pieces(); ++i)
    for (int k = 0; k <= n; ++k) {
      const double t = traj.durations()[Eigen::Index(i)] * k / n;
      MincoSnap::Row z[4];
      traj.evaluate_derivatives(i, t, 4, z);
      const Eigen::Vector3d p = z[0].head(3).transpose();
      Eigen::Vector3d unused;
      const double clearance = map.distance(p, unused), speed = z[1].head(3).norm();
      const double rate = std::max(std::abs(z[1][3]), std::abs(z[1][4]));
      stats_.top_speed = std::max(stats_.top_speed, speed);
      stats_.top_gimbal_rate = std::max(stats_.top_gimbal_rate, rate);
      stats_.min_clearance = std::min(stats_.min_clearance, clearance);
      const std::string at = " at " + where(p) + ", " + std::to_string(t) + " s into piece " + std::to_string(i);
      if (clearance < hard.clearance)
        return platform::Status::error("local planner: clearance " + std::to_string(clearance) + " m below the drone radius" + at);
      if (speed > hard.max_speed) return platform::Status::error("local planner: speed " + std::to_string(speed) + " m/s" + at);
      if (rate > hard.max_gimbal_rate) return platform::Status::error("local planner: gimbal rate " + std::to_string(rate) + " rad/s" + at);
      if (z[2].head(3).norm() > hard.max_acceleration) return platform::Status::error("local planner: acceleration limit broken" + at);
      if (z[3].head(3).norm() > hard.max_jerk) return platform::Status::error("local planner: jerk limit broken" + at);
    }
  return platform::Status::ok();
}

}  // namespace flyco::planning
