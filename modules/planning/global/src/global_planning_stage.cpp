// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/global_planning_stage.hpp"

#include <algorithm>

namespace flyco::planning {

GlobalPlanningStage::GlobalPlanningStage(GlobalPlannerConfig config, platform::Nanos budget)
    : planner_(config), budget_(budget) {}

platform::Status GlobalPlanningStage::run_cycle(const PlannerInput& input, platform::Nanos now) {
  const platform::Nanos t0 = platform::cpu_stopwatch_now();
  const platform::Status status = planner_.plan(input, plan_);
  const platform::Nanos took = platform::cpu_stopwatch_now() - t0;
  ++stats_.cycles;
  stats_.last_ms = double(took.count()) * 1e-6;
  stats_.max_ms = std::max(stats_.max_ms, stats_.last_ms);
  if (took > budget_) ++stats_.overruns;
  if (!status.is_ok()) {
    ++stats_.failures;
    last_error_ = status.message();
    return status;
  }
  const auto& path = plan_.route.path;
  message_.t_pub = now;
  ++message_.cycle;
  message_.count = std::uint32_t(std::min(path.size(), GlobalPath::kCapacity));
  message_.truncated = path.size() > GlobalPath::kCapacity;
  for (std::size_t i = 0; i < message_.count; ++i) {
    const RouteWaypoint& w = path[i];
    message_.points[i] = {w.pose.position.x(), w.pose.position.y(), w.pose.position.z(), w.pose.pitch, w.pose.yaw,
                          std::int32_t(w.viewpoint)};
  }
  output_.publish(message_);
  return status;
}

}  // namespace flyco::planning
