// SPDX-License-Identifier: Apache-2.0
#pragma once
// One local planning step (paper, "Planning Framework Overview" and "Viewpoint-constrained
// Trajectory Optimization"): the part of the latest global path within the horizon H ahead of
// the drone, refined by A* wherever a leg is not free, turned into a MINCO trajectory from the
// drone's current state that passes through every viewpoint exactly, and optimised (Eq. 19).
// The result is checked against the hard limits before it is offered: a trajectory that breaks
// one, like a failed search, is an error, and the caller keeps braking or hovering.
//
// Buffers are sized at construction for `max_points` path points; a call allocates nothing
// beyond what the A* and the optimiser hold already.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "flyco/planning/global_planning_stage.hpp"
#include "flyco/planning/grid_astar.hpp"
#include "flyco/planning/lbfgs.hpp"
#include "flyco/planning/minco_snap.hpp"
#include "flyco/planning/trajectory_cost.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::planning {

struct LocalPlannerConfig {
  double horizon = 10.0;           // m, H (paper, Implementation Details)
  // m: a longer leg is split evenly into free pieces. A leg that is one polynomial piece cannot
  // both cruise and slow to the rest the horizon ends in: with 8 m between the points an open
  // straight route flew at a median 0.69 m/s, with 2-4 m at 0.93 (the limit's 95 % aim).
  double max_piece_length = 3.0;
  std::size_t max_points = 48;     // path points in one horizon, A* corners included (at most 48)
  TrajectoryLimits limits;         // the hard limits the result is checked against
  double optimise_to = 0.95;       // share of each limit the soft penalties aim for
  double clearance_margin = 0.25;  // m added to the drone radius while optimising
  TrajectoryWeights weights;
  LbfgsOptions lbfgs;
  AstarOptions astar;
  int check_samples_per_piece = 32;
  // false: the paper's ablation "viewpoints as free waypoints" (the optimiser may move them
  // like any other path point, so the camera no longer passes through them exactly). The
  // horizon then ends at the last viewpoint within it, held by the end state: only the points
  // between the start and that end are free.
  bool viewpoints_fixed = true;
  double given_up_radius = 1.0;  // m: viewpoints this close to a place given up are left out
  // m, contact: a drone that starts inside the clearance moving towards an obstacle may get
  // closer while it stops (check()), never closer than this.
  double drone_radius = 0.55;
};

// Places the local planner gave up on, newest last; a ring once full (the global planner keeps
// its own copy of every one it has seen: `total` tells it which are new).
struct UnreachablePoints {
  static constexpr std::size_t kCapacity = 32;
  struct Point {
    float x = 0, y = 0, z = 0;
  };
  std::array<Point, kCapacity> points{};
  std::uint64_t total = 0;  // ever given up; points[(total - 1) % kCapacity] is the newest
  void add(const Eigen::Vector3d& p) {
    points[total % kCapacity] = {float(p.x()), float(p.y()), float(p.z())};
    ++total;
  }
  std::size_t held() const { return total < kCapacity ? std::size_t(total) : kCapacity; }
  std::uint64_t first_held() const { return total - held(); }
  // The k-th given up (0-based), while it is still held.
  Eigen::Vector3f at(std::uint64_t k) const {
    const Point& p = points[k % kCapacity];
    return {p.x, p.y, p.z};
  }
  // Whether a place still held lies within `radius` of `p`.
  bool near(const Eigen::Vector3f& p, float radius) const {
    for (std::uint64_t k = first_held(); k < total; ++k)
      if ((at(k) - p).squaredNorm() <= radius * radius) return true;
    return false;
  }
};

// The aircraft and gimbal now (world ENU; angles in rad). Replanning from the trajectory in use
// carries the jerk too (of the angles as well): a replan that zeroed the jerk 20 times a second would never let the
// acceleration build up.
struct LocalState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero(),
                  acceleration = Eigen::Vector3d::Zero(), jerk = Eigen::Vector3d::Zero();
  double pitch = 0, yaw = 0, pitch_rate = 0, yaw_rate = 0;
  Eigen::Vector2d angle_acceleration = Eigen::Vector2d::Zero(), angle_jerk = Eigen::Vector2d::Zero();  // pitch, yaw
};

// Any map the local planner uses answers both questions.
class LocalPlannerMap : public LocalMap, public ClearanceField {};

struct LocalPlanStats {
  std::size_t points = 0, viewpoints = 0, astar_legs = 0;
  LbfgsResult optimiser;
  double top_speed = 0, top_gimbal_rate = 0, min_clearance = 0;
  double required_clearance = 0;  // the limit's clearance, or less where the drone starts closer than that
  std::int32_t blocked_point = -1;  // path point a failed plan could not fly towards (-1: none known)
  double time_ratio = 0;     // how much slower it must fly to keep every dynamic limit (<= 1: none broken)
  // The limit time_ratio is closest to ("speed", "gimbal rate", "acceleration", "jerk"): what
  // holds the trajectory back when time_ratio is near 1; well below 1, none does.
  const char* binding = "";
  std::uint32_t reoptimised = 0;  // optimised again with tighter soft limits after a breach
  std::uint32_t stretches = 0;    // times the durations were stretched to keep them
  std::uint32_t escapes = 0;      // 1: it started inside the clearance and first moves out of it
};

class LocalPlanner {
 public:
  explicit LocalPlanner(LocalPlannerConfig config = {});

  // `from` is the first point of `path` not yet passed. Errors, each with the reason: a
  // non-finite state, nothing left in the path, a leg A* cannot free, the optimiser failing, or
  // the result breaking a hard limit.
  // Viewpoints within given_up_radius of a place in `given_up` are left out (their points are
  // not flown through; see LocalPlanningStage).
  platform::Status plan(const LocalState& state, const GlobalPath& path, std::size_t from, const LocalPlannerMap& map,
                        const UnreachablePoints* given_up = nullptr);
  // Whether `p` lies within given_up_radius of a place in `given_up`.
  bool given_up_near(const UnreachablePoints& given_up, const Eigen::Vector3d& p) const;

  // Before plan(): when the trajectory in use reaches global path point `source`, in seconds
  // from the new plan's start. plan() starts its durations from these (warm start), so a replan
  // carries on the motion the last one began instead of deciding it afresh: from rest, a
  // minimum-snap plan barely moves in its first tenths of a second, and re-deciding that 20
  // times a second would never get the drone going. plan() uses and clears them.
  void hint_arrival(std::int32_t source, double seconds);

  const MincoSnap& trajectory() const { return cost_.trajectory(); }
  const LocalPlanStats& stats() const { return stats_; }
  const std::vector<LocalPathPoint>& points() const { return points_; }

 private:
  // Samples the trajectory against the hard limits into stats_ and worst_; true when it keeps
  // them all. breach() says which it broke, and where.
  bool check(const LocalPlannerMap& map);
  // Starting inside the clearance: a first, free point straight out of it (true when added).
  bool add_escape_point(const LocalState& s, const LocalPlannerMap& map);
  // The escape move alone, when the whole horizon failed the check (true: it passed).
  bool fly_out(const MincoSnap::BoundaryState& head, const LocalPlannerMap& map);
  static constexpr double kEscapeStep = 0.1;  // m beyond the clearance
  static constexpr double kMaxEscape = 0.5;   // m, the longest escape move
  platform::Status breach() const;
  void apply_arrival_hints();
  // Splits every leg of points_ (from `s`) longer than max_piece_length, while max_points allows.
  void split_long_legs(const LocalState& s);

  LocalPlannerConfig config_;
  GridAstar astar_;
  Lbfgs lbfgs_;
  TrajectoryCost cost_;
  std::vector<LocalPathPoint> points_, split_;
  std::vector<double> durations_;
  std::vector<std::pair<std::int32_t, double>> hints_;
  std::vector<Eigen::Vector3f> detour_;
  Eigen::VectorXd x_, gradient_;
  LocalPlanStats stats_;
  struct {
    Eigen::Vector3d clearance_at = Eigen::Vector3d::Zero(), dynamic_at = Eigen::Vector3d::Zero();
    const char* dynamic_kind = "";
  } worst_;
};

}  // namespace flyco::planning
