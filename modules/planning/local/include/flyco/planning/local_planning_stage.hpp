// SPDX-License-Identifier: Apache-2.0
#pragma once
// The local planner's runtime wrapper, run by the 20 Hz thread (paper, "Planning Framework
// Overview"): each cycle it advances along the newest global path, replans from where the
// trajectory in use says the drone is now (position through jerk, and the angles' derivatives,
// stay continuous across replans), and publishes the result for the controller.
//
// What happens when a cycle fails (the paper's framework leaves it to the implementation; these
// are the rules an integrator can rely on):
//   - the trajectory in use stays valid until a new one replaces it: a failed replan keeps it,
//     as long as the current map shows no collision on it within the stopping distance;
//   - otherwise (no feasible trajectory and none in use, or an obstacle within stopping
//     distance) the stage publishes a brake: the controller stops the aircraft and hovers, and
//     the log says why. The stage keeps trying to plan from the measured state and resumes;
//   - every cycle publishes (the new trajectory, the one in use again, or the brake), so the
//     controller's watchdog sees a live planner.
// Progress: a global path point counts as passed when the trajectory in use has passed the time
// at which it goes through that point. A new route (new cycle) starts again from its first
// point. Within commit_time of the next path point the trajectory in use is flown into it
// without replanning (while the map shows that stretch clear), so every point is flown through
// exactly, not approached forever by ever-fresh optimisations.
// Unreachable points: when the drone has hovered for give_up_after seconds, every replan
// failing while the point it could not fly towards stays the same place (a viewpoint the
// prediction put inside the real structure, or beyond something only the LiDAR has seen), the
// stage gives that viewpoint up: it passes it, flies on to the next, and lists its position in
// the statistics so the global planner keeps its viewpoints away from there. Viewpoints of later
// routes within the planner's given_up_radius of a listed place are passed too (the global
// cycle that learns of it may already be on its way). Waypoints (the way home) are never given up.
#include <cstdint>
#include <string>
#include <vector>

#include "flyco/planning/camera_lever_arm.hpp"
#include "flyco/planning/local_planner.hpp"
#include "flyco/planning/local_trajectory.hpp"
#include "flyco/platform/latest_value.hpp"
#include "flyco/platform/log.hpp"

namespace flyco::planning {

struct LocalStageConfig {
  LocalPlannerConfig planner;
  double max_tracking_error = 1.0;   // m: further from the reference, replan from the measured state
  double brake_deceleration = 1.0;   // m/s^2 the stopping distance assumes
  double reaction_time = 0.25;       // s of travel before braking starts (a cycle, the command path)
  double check_step = 0.05;          // s between samples of the trajectory in use when it is re-checked
  // s: when the trajectory in use reaches the next path point within this time, and the map
  // shows the way there clear, it is flown into that point without replanning.
  double commit_time = 1.0;
  platform::Nanos budget = std::chrono::milliseconds(50);  // the 20 Hz period
  // s of failed replans towards the same place before it is given up. Below the mission's
  // planner hover (5 s) with room for the recovery it then needs (1 s).
  double give_up_after = 1.5;
  // The gimbal's pivot in the body frame (FLU, m). The route's viewpoints are where the camera
  // must be; the stage flies the body to each one less this arm (camera_lever_arm.hpp).
  Eigen::Vector3d camera_in_body = Eigen::Vector3d::Zero();
};

struct LocalStageStats {
  std::uint64_t cycles = 0, plans = 0, failures = 0, overruns = 0;
  std::uint64_t kept = 0;    // failed replans flown on with the trajectory in use
  std::uint64_t held = 0;    // cycles not replanned: the next path point is within commit_time, the way clear
  std::uint64_t brakes = 0;  // times braking started
  double last_ms = 0, max_ms = 0;  // compute time per cycle
  std::uint64_t route_cycle = 0;   // the current route (GlobalPath::cycle)
  std::uint32_t next_point = 0;    // its first point not yet passed
  std::uint32_t viewpoints_passed = 0;  // flown through, over every route
  // The newest trajectory planned: its length along its points (m), its duration (s), the
  // viewpoints in it, and how close it comes to its binding limit (LocalPlanStats). A slow leg
  // reads here as a low length / duration with the limit that causes it, or with none near 1.
  double plan_metres = 0, plan_seconds = 0, plan_time_ratio = 0;
  std::uint32_t plan_viewpoints = 0;
  const char* plan_binding = "";
  bool braking = false;
  bool route_complete = false;
  // The newest route has no points: the global planner sees nothing left to fly to. The stage
  // brakes into a hover then, which is what it was asked, not a failure to plan.
  bool route_empty = false;
  UnreachablePoints unreachable;
};

// The state a replan starts from when the aircraft is on the reference `r`.
LocalState state_on(const TrajectorySample& r);

class LocalPlanningStage {
 public:
  explicit LocalPlanningStage(LocalStageConfig config = {});

  // `measured`: the aircraft and gimbal now (telemetry); `route`: the newest global route (count
  // 0 when there is none), its viewpoints the camera's positions. Returns the planner's error when this cycle's replan failed (the
  // published message then says whether the old trajectory is kept or the drone brakes).
  platform::Status run_cycle(const LocalState& measured, const GlobalPath& route, const LocalPlannerMap& map,
                             platform::Nanos now);

  const platform::LatestValue<LocalTrajectory>& output() const { return output_; }
  const LocalStageStats& stats() const { return stats_; }  // the planning thread's
  // Any thread: the statistics as of the last cycle's end.
  const platform::LatestValue<LocalStageStats>& published_stats() const { return stats_out_; }
  const LocalPlanner& planner() const { return planner_; }
  const std::string& last_error() const { return last_error_; }

 private:
  void advance_progress(const GlobalPath& path, platform::Nanos now);
  // Seconds until the trajectory in use reaches the next path point (negative: none).
  double next_point_due(platform::Nanos now) const;
  // Whether the trajectory in use keeps the drone radius for the next `until` seconds.
  bool clear_until(const LocalPlannerMap& map, platform::Nanos now, double until) const;
  // The reference now, or `measured` when there is none or the aircraft is too far from it;
  // `on_reference` says which.
  LocalState start_state(const LocalState& measured, platform::Nanos now, bool& on_reference) const;
  // Whether the trajectory in use meets an obstacle within the stopping distance from `now`.
  bool collision_ahead(const LocalPlannerMap& map, const LocalState& measured, platform::Nanos now) const;
  void publish(platform::Nanos now);
  void brake(const char* why);  // to the message; published at the cycle's end
  void forget_trajectory_in_use();  // its points, times and viewpoints
  void record_plan_shape(const LocalState& start);  // the plan_* figures of stats_
  // Passes the route's next points that lie near a place already given up.
  void pass_unreachable(const GlobalPath& path);
  // After a failed replan: gives the next path point up once it has failed long enough.
  void note_failure(const GlobalPath& path, platform::Nanos now);
  bool near_unreachable(const Eigen::Vector3d& p) const;

  LocalStageConfig config_;
  LocalPlanner planner_;
  GlobalPath body_route_;  // this cycle's route with its viewpoints moved to the body (a member: 12 kB)
  LocalTrajectory message_;  // the last published message; while following, the trajectory in use
  platform::LatestValue<LocalTrajectory> output_;
  std::uint64_t route_cycle_ = 0;     // the route the progress counts on
  std::uint64_t in_use_cycle_ = 0;    // the route the trajectory in use was planned on
  std::vector<std::int32_t> in_use_sources_;  // per point of the trajectory in use
  std::vector<double> in_use_times_;          // s from t_start at which it passes that point
  std::vector<bool> in_use_viewpoints_;       // whether that point is a viewpoint of its route
  std::size_t in_use_counted_ = 0;            // its points already counted in viewpoints_passed
  LocalStageStats stats_;
  platform::LatestValue<LocalStageStats> stats_out_;
  std::string last_error_;
  platform::LogThrottle failure_log_{std::chrono::seconds(1)};
  // The failing streak: since when replans towards `stuck_at` have failed (negative: none).
  platform::Nanos stuck_since_{-1};
  Eigen::Vector3d stuck_at_ = Eigen::Vector3d::Zero();
};

}  // namespace flyco::planning
