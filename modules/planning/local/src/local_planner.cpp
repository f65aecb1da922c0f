// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/local_planner.hpp"
#include "flyco/planning/local_trajectory.hpp"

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

LocalPathPoint make_point(const Eigen::Vector3d& p, double pitch, double yaw, bool fixed, std::int32_t source) {
  LocalPathPoint out;
  out.q << p.x(), p.y(), p.z(), pitch, yaw;
  out.fixed = fixed;
  out.source = source;
  return out;
}

// Whether the last point in `points` is one of the route's viewpoints (not an A* corner, an
// escape move or a cut).
bool ends_on_viewpoint(const std::vector<LocalPathPoint>& points, const GlobalPath& path) {
  if (points.empty() || points.back().source < 0) return false;
  const auto k = std::size_t(points.back().source);
  return k < path.count && path.points[k].viewpoint >= 0;
}

// How far a drone moving at `speed` travels before it stops, braking as hard as the limits let
// it from zero acceleration: the jerk ramps the deceleration up and down again (a triangle while
// the speed is below a^2/j, a trapezoid above).
double stopping_distance(double speed, const TrajectoryLimits& limits) {
  const double a = limits.max_acceleration, j = limits.max_jerk;
  if (!(speed > 0) || !(a > 0) || !(j > 0)) return 0;
  if (speed <= a * a / j) return speed * std::sqrt(speed / j);
  return speed * speed / (2 * a) + speed * a / (2 * j);
}

// The message to the controller holds LocalTrajectory::kMaxPieces pieces, one per point.
// A* needs no cell the trajectory check will refuse: its radius next to the start and the goal
// is at least the trajectory's clearance (a drone that starts closer has A*'s own escape rule,
// as the check has).
LocalPlannerConfig clamped(LocalPlannerConfig c) {
  c.max_points = std::min(c.max_points, LocalTrajectory::kMaxPieces);
  c.astar.min_radius = std::max(c.astar.min_radius, float(c.limits.clearance));
  c.astar.safe_radius = std::max(c.astar.safe_radius, c.astar.min_radius);
  return c;
}

}  // namespace

LocalPlanner::LocalPlanner(LocalPlannerConfig config)
    : config_(clamped(config)), astar_(config_.astar), lbfgs_(6 * config_.max_points, config.lbfgs) {
  points_.reserve(config.max_points);
  split_.reserve(config.max_points);
  durations_.reserve(config.max_points);
  detour_.reserve(config.max_points);
  hints_.reserve(config.max_points);
  x_.setZero(Eigen::Index(6 * config_.max_points));
  gradient_.setZero(x_.size());
}

bool LocalPlanner::add_escape_point(const LocalState& s, const LocalPlannerMap& map) {
  // A drone inside the clearance (a gust, an obstacle seen late, the predicted surface standing
  // in for one) first moves straight out along the distance field's gradient, to the clearance
  // plus a step, within a short first piece. Left to the optimiser, a long first piece carries
  // on whatever drift the drone has towards what it is near, and the plan is refused for
  // getting closer (see check()); hover after hover, the planner-failure failsafe lands it there.
  Eigen::Vector3d away;
  const double d = map.distance(s.position, away);
  const double need = config_.limits.clearance + kEscapeStep - d;
  if (!(d > 0) || !(need > 0) || !away.allFinite() || away.norm() < 0.5) return false;
  const Eigen::Vector3d out = s.position + away.normalized() * std::min(need, kMaxEscape);
  Eigen::Vector3d unused;
  if (!(map.distance(out, unused) > d)) return false;  // no better out there (a corner, a slot)
  points_.push_back(make_point(out, s.pitch, s.yaw, false, -1));
  ++stats_.escapes;
  return true;
}

bool LocalPlanner::given_up_near(const UnreachablePoints& given_up, const Eigen::Vector3d& p) const {
  return given_up.near(p.cast<float>(), float(config_.given_up_radius));
}

platform::Status LocalPlanner::plan(const LocalState& s, const GlobalPath& path, std::size_t from, const LocalPlannerMap& map,
                                    const UnreachablePoints* given_up) {
  stats_ = {};
  points_.clear();
  durations_.clear();
  const bool finite = s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite() && s.jerk.allFinite() && s.angle_acceleration.allFinite() && s.angle_jerk.allFinite() &&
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
  if (add_escape_point(s, map)) {
    at = points_.back().q.head<3>().transpose();
    travelled = (at - s.position).norm();
  }
  for (std::size_t k = from; k < path.count && travelled < config_.horizon; ++k) {
    const GlobalPathPoint& g = path.points[k];
    Eigen::Vector3d q(g.x, g.y, g.z);
    double pitch = g.pitch, yaw = unwrap(g.yaw);
    if (!q.allFinite() || !std::isfinite(pitch) || !std::isfinite(yaw))
      return platform::Status::error("local planner: path point " + std::to_string(k) + " is not finite");
    if (given_up != nullptr && g.viewpoint >= 0 && given_up_near(*given_up, q)) continue;
    bool fixed = config_.viewpoints_fixed && g.viewpoint >= 0;
    auto source = std::int32_t(k);
    const double leg = (q - at).norm();
    if (leg < 1e-3) continue;  // already there
    if (travelled + leg > config_.horizon) {  // cut at the horizon: a free end point
      // With the viewpoints free (the ablation), the horizon ends at the last viewpoint within
      // it instead: the tail state holds it, so the optimiser moves only the intermediate
      // points (paper, "Viewpoint-constrained trajectory optimization" ablation). Cut mid-leg,
      // a route that turns back past the drone put the end beside the drone, the free
      // viewpoint before it collapsed onto the start, and the drone "passed" it in place,
      // route after route (shed seed 5 hovered 860 s).
      if (!config_.viewpoints_fixed && ends_on_viewpoint(points_, path)) break;
      // Where the cut falls inside an obstacle (a tree on the leg), it moves back along the leg
      // to free space: the horizon may end short, never inside something.
      double f = (config_.horizon - travelled) / leg;
      while (f > 0 && !astar_.passable(map, (at + f * (q - at)).cast<float>(), at.cast<float>(), at.cast<float>()))
        f -= 0.25 / leg;
      if (f <= 0) break;  // nothing free on this leg within the horizon: end at the last point
      q = at + f * (q - at);
      pitch = at_pitch + f * (pitch - at_pitch);
      yaw = at_yaw + f * (yaw - at_yaw);
      fixed = false;
      source = -1;
    }
    // A point the map cannot let the drone reach yet (outside the grid's window, or within
    // the drone radius of something seen since the route was planned): fly as far towards it
    // as is free and end the horizon there, as at the horizon's cut. The next replan, from
    // further on with the window moved, goes on, and the global planner moves the point.
    bool cut_short = false;
    if (!astar_.passable(map, q.cast<float>(), at.cast<float>(), at.cast<float>())) {
      const double step = 0.25 / leg;
      double f = 1.0 - step;
      while (f > 0 && !astar_.passable(map, (at + f * (q - at)).cast<float>(), at.cast<float>(), at.cast<float>())) f -= step;
      if (f <= 2 * step) {  // not even a step free towards it: end at the last point
        stats_.blocked_point = std::int32_t(k);
        break;
      }
      q = at + f * (q - at);
      pitch = at_pitch + f * (pitch - at_pitch);
      yaw = at_yaw + f * (yaw - at_yaw);
      fixed = false;
      source = -1;
      cut_short = true;
    }
    if (!astar_.segment_free(map, at.cast<float>(), q.cast<float>())) {
      if (auto status = astar_.search(map, at.cast<float>(), q.cast<float>(), detour_); !status.is_ok()) {
        stats_.blocked_point = std::int32_t(k);
        return platform::Status::error("local planner: " + status.message());
      }
      ++stats_.astar_legs;
      for (std::size_t c = 1; c + 1 < detour_.size(); ++c) {
        const double f = double(c) / double(detour_.size() - 1);
        if (points_.size() >= config_.max_points) break;
        points_.push_back(make_point(detour_[c].cast<double>(), at_pitch + f * (pitch - at_pitch), at_yaw + f * (yaw - at_yaw), false, -1));
      }
    }
    if (points_.size() >= config_.max_points)
      return platform::Status::error("local planner: more than " + std::to_string(config_.max_points) + " points in the horizon");
    points_.push_back(make_point(q, pitch, yaw, fixed, source));
    travelled += leg;
    at = q;
    at_pitch = pitch;
    at_yaw = yaw;
    if (cut_short) break;
  }
  if (points_.empty()) return platform::Status::error("local planner: the drone is at the end of the path");
  split_long_legs(s);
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
  apply_arrival_hints();
  MincoSnap::BoundaryState head = MincoSnap::BoundaryState::Zero(), tail = MincoSnap::BoundaryState::Zero();
  head.row(0) << s.position.x(), s.position.y(), s.position.z(), s.pitch, s.yaw;
  head.row(1) << s.velocity.x(), s.velocity.y(), s.velocity.z(), s.pitch_rate, s.yaw_rate;
  head.row(2) << s.acceleration.x(), s.acceleration.y(), s.acceleration.z(), s.angle_acceleration.x(), s.angle_acceleration.y();
  head.row(3) << s.jerk.x(), s.jerk.y(), s.jerk.z(), s.angle_jerk.x(), s.angle_jerk.y();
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
  // The soft penalties leave the odd sample a little over a hard dynamic limit. First the same
  // problem again from this solution with the soft limits tightened by what was broken (the
  // optimiser reshapes the whole horizon); then, as a last resort, the same path flown slower
  // (the head state is kept, so the shape moves slightly and is checked again).
  // A trajectory that cuts into an obstacle (the optimiser settled in a local minimum with a
  // corner through a tree) gets the same second chance with the clearance it broke added to the
  // margin and the collision penalty four times as heavy.
  if (check(map)) return platform::Status::ok();
  if (stats_.min_clearance < stats_.required_clearance) {
    soft.clearance += stats_.required_clearance - stats_.min_clearance;
    TrajectoryWeights heavier = config_.weights;
    heavier.collision *= 4;
    cost_.set_weights(heavier);
  } else {
    const double tighten = 1.0 / (stats_.time_ratio * stats_.time_ratio);
    soft.max_speed *= tighten;
    soft.max_acceleration *= tighten;
    soft.max_jerk *= tighten;
    soft.max_gimbal_rate *= tighten;
  }
  cost_.set_limits(soft);
  const LbfgsResult again = lbfgs_.minimise(cost_, x);
  stats_.optimiser.iterations += again.iterations;
  stats_.optimiser.evaluations += again.evaluations;
  ++stats_.reoptimised;
  if (again.stop == LbfgsStop::kNotFinite || !std::isfinite(cost_.evaluate(x, gradient_.head(n))))
    return platform::Status::error("local planner: the optimiser found no finite trajectory");
  for (int attempt = 0;; ++attempt) {
    if (check(map)) return platform::Status::ok();
    const bool dynamic_only = stats_.min_clearance >= stats_.required_clearance;
    if (!dynamic_only && stats_.escapes > 0 && fly_out(head, map)) return platform::Status::ok();
    if (!dynamic_only || attempt == 2 || !cost_.stretch_time(1.02 * stats_.time_ratio)) return breach();
    ++stats_.stretches;
  }
}

void LocalPlanner::split_long_legs(const LocalState& s) {
  if (!(config_.max_piece_length > 0)) return;
  split_.clear();
  MincoSnap::Row at;
  at << s.position.x(), s.position.y(), s.position.z(), s.pitch, s.yaw;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const LocalPathPoint& p = points_[i];
    const double leg = (p.q.head(3) - at.head(3)).norm();
    // Room left after every point still to come has its place.
    const std::size_t room = config_.max_points - split_.size() - (points_.size() - i);
    const auto pieces = std::size_t(std::min<double>(std::ceil(leg / config_.max_piece_length), double(room + 1)));
    for (std::size_t k = 1; k < pieces; ++k) {
      LocalPathPoint mid;
      mid.q = at + (double(k) / double(pieces)) * (p.q - at);
      split_.push_back(mid);  // free, standing for no global path point
    }
    split_.push_back(p);
    at = p.q;
  }
  points_.swap(split_);
}

bool LocalPlanner::fly_out(const MincoSnap::BoundaryState& head, const LocalPlannerMap& map) {
  // The whole horizon could not be optimised clear from inside the clearance: fly the escape
  // move alone, to rest at the escape point, in the shortest of a few durations that passes the
  // check. The next cycle plans the route from outside the clearance.
  const LocalPathPoint out = points_.front();
  points_.assign(1, out);
  const double length = (out.q.head(3) - head.row(0).head(3)).norm();
  // Nothing is optimised here: the cost only forms the trajectory, and check() judges it.
  double duration = std::max(0.6, length / (0.8 * config_.limits.max_speed));
  for (int attempt = 0; attempt < 6; ++attempt, duration *= 1.3) {
    durations_.assign(1, duration);
    cost_.setup(head, MincoSnap::BoundaryState::Zero(), points_, durations_, &map, config_.limits, config_.weights);
    auto x = x_.head(Eigen::Index(cost_.variables()));
    cost_.initial(x);
    if (!std::isfinite(cost_.evaluate(x, gradient_.head(x.size())))) continue;
    if (check(map)) {
      stats_.points = 1;
      stats_.viewpoints = 0;
      return true;
    }
  }
  return false;
}

void LocalPlanner::hint_arrival(std::int32_t source, double seconds) {
  if (hints_.size() < hints_.capacity() && std::isfinite(seconds)) hints_.push_back({source, seconds});
}

void LocalPlanner::apply_arrival_hints() {
  // Between two hinted points (or the start and the first), the pieces keep their proportions
  // and take the hinted time between them; pieces after the last hint keep their defaults.
  std::size_t anchor = 0;  // first piece after the last anchor
  double anchor_time = 0, hinted_sum = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    hinted_sum += durations_[i];
    const std::int32_t source = points_[i].source;
    if (source < 0) continue;
    for (const auto& [hinted, t] : hints_) {
      if (hinted != source || t - anchor_time < 0.05) continue;
      const double scale = (t - anchor_time) / hinted_sum;
      for (std::size_t k = anchor; k <= i; ++k) durations_[k] *= scale;
      anchor = i + 1;
      anchor_time = t;
      hinted_sum = 0;
      break;
    }
  }
  hints_.clear();
}

bool LocalPlanner::check(const LocalPlannerMap& map) {
  const MincoSnap& traj = cost_.trajectory();
  const TrajectoryLimits& hard = config_.limits;
  stats_.min_clearance = 1e9;
  // A drone already closer to something than the clearance (pushed by a gust, or an obstacle
  // seen late) must still be allowed to fly away: it may not get any closer than it is now,
  // rather than keep the whole clearance from its first metre. Else every plan is refused,
  // it hovers where it is, and the planner-failure failsafe lands it there.
  // And one still moving towards it cannot stop at once: the distance the quickest stop at the
  // hard limits needs is allowed on top, down to the drone's radius at most.
  constexpr double kEscapeTolerance = 0.02;  // m, the map's interpolation between two samples
  Eigen::Vector3d away;
  MincoSnap::Row start[3];
  traj.evaluate_derivatives(0, 0.0, 3, start);
  const double at_start = map.distance(start[0].head(3).transpose(), away);
  const double approach = away.allFinite() ? std::max(0.0, -start[1].head(3).dot(away.transpose())) : 0.0;
  const double unavoidable = kEscapeTolerance + stopping_distance(approach, hard);
  stats_.required_clearance =
      at_start < hard.clearance
          ? std::max(0.0, std::min(at_start - kEscapeTolerance, std::max(config_.drone_radius, at_start - unavoidable)))
          : hard.clearance;
  // The limits are on what the plan asks, not on where it starts: the trajectory in use, checked
  // a sample apart, can be a hair over a limit between two samples, and a plan from there that
  // had to be under it at once would be refused however it is timed (stretching cannot change
  // the start). Such a start is allowed to its own speed and acceleration, never more.
  const double top_speed = std::max(hard.max_speed, start[1].head(3).norm());
  const double top_acceleration = std::max(hard.max_acceleration, start[2].head(3).norm());
  stats_.top_speed = stats_.top_gimbal_rate = stats_.time_ratio = 0;
  // The worst sample of each kind, so a breach is reported where it is worst.
  worst_ = {};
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
      if (clearance < stats_.min_clearance) {
        stats_.min_clearance = clearance;
        worst_.clearance_at = p;
      }
      // How much slower the trajectory would have to be flown for this sample to keep every
      // dynamic limit: speed and gimbal rate scale with 1/k, acceleration 1/k^2, jerk 1/k^3.
      const std::pair<double, const char*> ratios[] = {
          {speed / top_speed, "speed"},
          {rate / hard.max_gimbal_rate, "gimbal rate"},
          {std::sqrt(z[2].head(3).norm() / top_acceleration), "acceleration"},
          {std::cbrt(z[3].head(3).norm() / hard.max_jerk), "jerk"}};
      for (const auto& [ratio, kind] : ratios)
        if (ratio > stats_.time_ratio) {
          stats_.time_ratio = ratio;
          worst_.dynamic_kind = kind;
          worst_.dynamic_at = p;
        }
    }
  stats_.binding = worst_.dynamic_kind;
  return stats_.min_clearance >= stats_.required_clearance && stats_.time_ratio <= 1;
}

platform::Status LocalPlanner::breach() const {
  // Strings only on the failure path: the check runs every cycle, and a breach it retries is
  // not reported.
  if (stats_.min_clearance < stats_.required_clearance)
    return platform::Status::error("local planner: clearance " + std::to_string(stats_.min_clearance) + " m, below the " +
                                   std::to_string(stats_.required_clearance) + " m required, at " + where(worst_.clearance_at));
  return platform::Status::error("local planner: " + std::string(worst_.dynamic_kind) + " limit broken by " +
                                 std::to_string(100 * (stats_.time_ratio - 1)) + "% (in time) at " + where(worst_.dynamic_at));
}

}  // namespace flyco::planning
