// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/local_planning_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flyco::planning {
namespace {

using platform::to_seconds;

bool finite(const LocalState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite() && s.jerk.allFinite() && s.angle_acceleration.allFinite() && s.angle_jerk.allFinite() && std::isfinite(s.pitch) &&
         std::isfinite(s.yaw) && std::isfinite(s.pitch_rate) && std::isfinite(s.yaw_rate);
}

}  // namespace

LocalPlanningStage::LocalPlanningStage(LocalStageConfig config) : config_(config), planner_(config.planner) {
  in_use_sources_.reserve(config.planner.max_points);
  in_use_times_.reserve(config.planner.max_points);
  in_use_viewpoints_.reserve(config.planner.max_points);
}

void LocalPlanningStage::advance_progress(const GlobalPath& path, platform::Nanos now) {
  if (message_.mode != TrajectoryMode::kFollow) return;
  const double elapsed = to_seconds(now - message_.t_start);
  // Viewpoints the trajectory in use has flown through, whatever route came since: the global
  // planner sends a new route every second, often before the drone reaches the first viewpoint
  // of the last one, and counting only on the route it was planned on missed nearly all of them.
  for (; in_use_counted_ < in_use_times_.size() && in_use_times_[in_use_counted_] <= elapsed; ++in_use_counted_)
    if (in_use_viewpoints_[in_use_counted_]) ++stats_.viewpoints_passed;
  if (in_use_cycle_ != route_cycle_) return;  // the progress along the route in use, in its own numbering
  for (std::size_t i = 0; i < in_use_sources_.size() && in_use_times_[i] <= elapsed; ++i) {
    const std::int32_t source = in_use_sources_[i];
    if (source < 0 || std::uint32_t(source) < stats_.next_point || std::uint32_t(source) >= path.count) continue;
    stats_.next_point = std::uint32_t(source) + 1;
  }
}

double LocalPlanningStage::next_point_due(platform::Nanos now) const {
  if (message_.mode != TrajectoryMode::kFollow || in_use_cycle_ != route_cycle_) return -1;
  const double elapsed = to_seconds(now - message_.t_start);
  for (std::size_t i = 0; i < in_use_sources_.size(); ++i)
    if (in_use_sources_[i] >= 0 && std::uint32_t(in_use_sources_[i]) >= stats_.next_point) return in_use_times_[i] - elapsed;
  return -1;
}

bool LocalPlanningStage::clear_until(const LocalPlannerMap& map, platform::Nanos now, double until) const {
  const double elapsed = to_seconds(now - message_.t_start);
  Eigen::Vector3d unused;
  for (double t = elapsed; t <= elapsed + until + config_.check_step; t += config_.check_step)
    if (map.distance(sample_trajectory(message_, std::min(t, elapsed + until)).position, unused) < config_.planner.limits.clearance)
      return false;
  return true;
}

LocalState state_on(const TrajectorySample& r) {
  LocalState s;
  s.position = r.position;
  s.velocity = r.velocity;
  s.acceleration = r.acceleration;
  s.jerk = r.jerk;
  s.angle_acceleration = r.angle_acceleration;
  s.angle_jerk = r.angle_jerk;
  s.pitch = r.pitch;
  s.yaw = r.heading;
  s.pitch_rate = r.pitch_rate;
  s.yaw_rate = r.heading_rate;
  return s;
}

LocalState LocalPlanningStage::start_state(const LocalState& measured, platform::Nanos now, bool& on_reference) const {
  on_reference = false;
  if (message_.mode != TrajectoryMode::kFollow) return measured;
  const TrajectorySample r = sample_trajectory(message_, to_seconds(now - message_.t_start));
  // Far from the reference (a gust, a brake that was not planned), planning from it would ask
  // the controller for a jump: start from where the aircraft is instead.
  if (!((r.position - measured.position).norm() <= config_.max_tracking_error)) return measured;
  on_reference = true;
  return state_on(r);
}

bool LocalPlanningStage::collision_ahead(const LocalPlannerMap& map, const LocalState& measured, platform::Nanos now) const {
  const double speed = measured.velocity.allFinite() ? measured.velocity.norm() : 0.0;
  // The next check is a cycle away: what is clear now must stay clear for one more cycle of travel.
  // And the samples are a check_step apart: one more step of travel covers the gap between them.
  const double stopping = speed * (config_.reaction_time + to_seconds(config_.budget) + config_.check_step) +
                          speed * speed / (2 * config_.brake_deceleration);
  const double radius = config_.planner.limits.clearance;
  const double elapsed = to_seconds(now - message_.t_start);
  TrajectorySample previous = sample_trajectory(message_, elapsed);
  double travelled = 0;
  // Sampled until the stopping distance is covered (at least the point the aircraft is at).
  for (double t = elapsed;; t += config_.check_step) {
    const TrajectorySample s = sample_trajectory(message_, t);
    travelled += (s.position - previous.position).norm();
    previous = s;
    Eigen::Vector3d unused;
    if (map.distance(s.position, unused) < radius) return true;
    if (travelled > stopping || s.finished) return false;
  }
}

bool LocalPlanningStage::near_unreachable(const Eigen::Vector3d& p) const {
  return planner_.given_up_near(stats_.unreachable, p);
}

void LocalPlanningStage::pass_unreachable(const GlobalPath& path) {
  while (stats_.next_point < path.count) {
    const GlobalPathPoint& g = path.points[stats_.next_point];
    if (g.viewpoint < 0 || !near_unreachable(Eigen::Vector3d(g.x, g.y, g.z))) return;
    ++stats_.next_point;
  }
}

void LocalPlanningStage::note_failure(const GlobalPath& path, platform::Nanos now) {
  // The point the plan could not fly towards; when the planner cannot tell (the optimiser or a
  // hard limit failed), the next one.
  // Only while it hovers for want of a trajectory: a failure while the trajectory in use is
  // flown on may pass as the drone gets closer and the map fills in.
  if (!stats_.braking) {
    stuck_since_ = platform::Nanos{-1};
    return;
  }
  const std::int32_t blocked = planner_.stats().blocked_point;
  const std::uint32_t k = blocked >= 0 ? std::uint32_t(blocked) : stats_.next_point;
  // Only viewpoints are given up: a route's other points (the way home) must be flown.
  if (k >= path.count || path.points[k].viewpoint < 0) {
    stuck_since_ = platform::Nanos{-1};
    return;
  }
  const Eigen::Vector3d p(path.points[k].x, path.points[k].y, path.points[k].z);
  if (stuck_since_.count() < 0 || (p - stuck_at_).norm() > config_.planner.given_up_radius) {
    stuck_since_ = now;
    stuck_at_ = p;
    return;
  }
  if (to_seconds(now - stuck_since_) < config_.give_up_after) return;
  stats_.unreachable.add(p);
  stuck_since_ = platform::Nanos{-1};
  FLYCO_LOG_WARN("local", "viewpoint %u at (%.1f, %.1f, %.1f) given up: no safe trajectory towards it for %.1f s", k, p.x(), p.y(), p.z(),
                 config_.give_up_after);
  pass_unreachable(path);
}

void LocalPlanningStage::publish(platform::Nanos now) {
  message_.t_pub = now;
  ++message_.sequence;
  output_.publish(message_);
}

void LocalPlanningStage::brake(const char* why) {
  if (!stats_.braking) {
    ++stats_.brakes;
    FLYCO_LOG_WARN("local", "braking and hovering: %s", why);
  }
  stats_.braking = true;
  message_.mode = TrajectoryMode::kBrake;
  message_.pieces = 0;
  forget_trajectory_in_use();
}

void LocalPlanningStage::forget_trajectory_in_use() {
  in_use_sources_.clear();
  in_use_times_.clear();
  in_use_viewpoints_.clear();
  in_use_counted_ = 0;
}

void LocalPlanningStage::record_plan_shape(const LocalState& start) {
  const LocalPlanStats& p = planner_.stats();
  double metres = 0;
  Eigen::Vector3d at = start.position;
  for (const LocalPathPoint& point : planner_.points()) {
    const Eigen::Vector3d q = point.q.head<3>().transpose();
    metres += (q - at).norm();
    at = q;
  }
  stats_.plan_metres = metres;
  stats_.plan_seconds = planner_.trajectory().durations().sum();
  stats_.plan_time_ratio = p.time_ratio;
  stats_.plan_viewpoints = std::uint32_t(p.viewpoints);
  stats_.plan_binding = p.binding;
}

platform::Status LocalPlanningStage::run_cycle(const LocalState& measured, const GlobalPath& route, const LocalPlannerMap& map,
                                               platform::Nanos now) {
  const platform::Nanos cpu0 = platform::cpu_stopwatch_now();
  // From here on every point is a place for the body: progress, the places given up and the
  // trajectory all refer to where the aircraft flies.
  const bool arm = !config_.camera_in_body.isZero();
  if (arm) move_viewpoints_to_body(route, config_.camera_in_body, body_route_);
  const GlobalPath& path = arm ? body_route_ : route;
  ++stats_.cycles;
  if (path.cycle != route_cycle_) {  // a new route: its progress starts again
    route_cycle_ = path.cycle;
    stats_.route_cycle = path.cycle;
    stats_.next_point = 0;
    stats_.route_complete = false;
  }
  advance_progress(path, now);
  pass_unreachable(path);
  stats_.route_empty = path.count == 0;

  platform::Status status = platform::Status::ok();
  if (!finite(measured)) {
    status = platform::Status::error("local planner: the measured drone state is not finite");
  } else if (path.count == 0) {
    status = platform::Status::error("local planner: no route to follow");
  } else if (stats_.next_point >= path.count) {
    // Route flown: the trajectory in use ends at rest on its last point; keep it.
    stats_.route_complete = true;
  } else if (const double due = next_point_due(now); due >= 0 && due <= config_.commit_time && clear_until(map, now, due)) {
    // The trajectory in use reaches the next path point soon, and the map shows the way there
    // clear: fly into it. A replan this close would start a few centimetres short of it with a
    // fresh optimisation each time, and could put the arrival off forever.
    ++stats_.held;
  } else {
    bool on_reference = false;
    const LocalState start = start_state(measured, now, on_reference);
    if (on_reference)
      for (std::size_t i = 0; i < in_use_sources_.size(); ++i)  // warm start from the trajectory in use
        if (in_use_sources_[i] >= 0) planner_.hint_arrival(in_use_sources_[i], in_use_times_[i] - to_seconds(now - message_.t_start));
    status = planner_.plan(start, path, stats_.next_point, map, &stats_.unreachable);
    if (status.is_ok()) {
      stuck_since_ = platform::Nanos{-1};
      if (!store_trajectory(planner_.trajectory(), now, message_)) {
        status = platform::Status::error("local planner: the trajectory has more pieces than the message holds");
      } else {
        ++stats_.plans;
        record_plan_shape(start);
        in_use_cycle_ = route_cycle_;
        forget_trajectory_in_use();
        double t = 0;
        for (std::size_t i = 0; i < planner_.points().size(); ++i) {
          t += message_.durations[i];
          const std::int32_t source = planner_.points()[i].source;
          in_use_sources_.push_back(source);
          in_use_times_.push_back(t);
          in_use_viewpoints_.push_back(source >= 0 && std::uint32_t(source) < path.count && path.points[std::size_t(source)].viewpoint >= 0);
        }
        if (stats_.braking) FLYCO_LOG_INFO("local", "trajectory found again: resuming the route at point %u", stats_.next_point);
        stats_.braking = false;
      }
    }
  }

  if (!status.is_ok()) {
    ++stats_.failures;
    last_error_ = status.message();
    std::uint64_t suppressed = 0;
    if (failure_log_.allow(now, suppressed))
      FLYCO_LOG_WARN("local", "%s (%llu similar failures held back)", last_error_.c_str(), (unsigned long long)suppressed);
    const bool usable = message_.mode == TrajectoryMode::kFollow && finite(measured) && path.count > 0 &&
                        !sample_trajectory(message_, to_seconds(now - message_.t_start)).finished;
    if (usable && !collision_ahead(map, measured, now)) {
      ++stats_.kept;  // the trajectory in use stays until a new one replaces it
    } else if (usable) {
      brake("the map shows a collision on the trajectory within stopping distance");
    } else if (!stats_.braking) {
      brake(last_error_.c_str());
    }
    if (finite(measured) && stats_.next_point < path.count) note_failure(path, now);
  } else if (stats_.route_complete && message_.mode == TrajectoryMode::kNone) {
    brake("route complete with no trajectory in use");
  }

  // Every cycle publishes, a new trajectory or the one in use again: the controller's watchdog
  // tells a live planner from a dead one by the message time.
  publish(now);
  const platform::Nanos took = platform::cpu_stopwatch_now() - cpu0;
  stats_.last_ms = to_seconds(took) * 1e3;
  stats_.max_ms = std::max(stats_.max_ms, stats_.last_ms);
  if (took > config_.budget) ++stats_.overruns;
  stats_out_.publish(stats_);
  return status;
}

}  // namespace flyco::planning
