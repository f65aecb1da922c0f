// SPDX-License-Identifier: Apache-2.0
#pragma once
// The global planner's runtime wrapper: the 1 Hz thread calls run_cycle() with the newest mesh
// and state; the route goes out as a fixed-size message through a latest-value channel, so the
// 20 Hz local planner takes the newest route without ever waiting, allocating or locking. A
// failed cycle (degenerate mesh, NaN state) publishes nothing: the last good route stays.
#include <array>
#include <cstdint>
#include <string>

#include "flyco/planning/global_planner.hpp"
#include "flyco/platform/clock.hpp"
#include "flyco/platform/latest_value.hpp"

namespace flyco::planning {

struct GlobalPathPoint {
  float x = 0, y = 0, z = 0;   // m, world ENU
  float pitch = 0, yaw = 0;    // rad, gimbal pitch (down negative) and heading
  std::int32_t viewpoint = -1; // index into the cycle's viewpoints, -1 for an intermediate waypoint
};

struct GlobalPath {
  static constexpr std::size_t kCapacity = 512;
  platform::Nanos t_pub{0};   // stack clock
  std::uint64_t cycle = 0;    // 1, 2, ... per published route
  std::uint32_t count = 0;    // valid points
  bool truncated = false;     // the route had more than kCapacity points (the rest is dropped)
  std::array<GlobalPathPoint, kCapacity> points{};
};

struct GlobalStageStats {
  std::uint64_t cycles = 0, failures = 0, overruns = 0;
  double last_ms = 0, max_ms = 0;  // compute time per cycle
};

class GlobalPlanningStage {
 public:
  // `budget`: a cycle that computes longer than this counts as an overrun (the 1 Hz period).
  explicit GlobalPlanningStage(GlobalPlannerConfig config, platform::Nanos budget = std::chrono::seconds(1));

  platform::Status run_cycle(const PlannerInput& input, platform::Nanos now);

  const platform::LatestValue<GlobalPath>& output() const { return output_; }
  const GlobalStageStats& stats() const { return stats_; }
  const GlobalPlan& last_plan() const { return plan_; }
  const GlobalPlanner& planner() const { return planner_; }
  const std::string& last_error() const { return last_error_; }

 private:
  GlobalPlanner planner_;
  platform::Nanos budget_;
  GlobalPlan plan_;
  GlobalPath message_;
  platform::LatestValue<GlobalPath> output_;
  GlobalStageStats stats_;
  std::string last_error_;
};

}  // namespace flyco::planning
