// SPDX-License-Identifier: Apache-2.0
#include "route_targets_record.hpp"

#include <chrono>
#include <vector>

namespace flyco::sim_app {

platform::Status RouteTargetsRecord::open(const std::filesystem::path& file) {
  path_ = file;
  file_.reset(std::fopen(file.c_str(), "w"));
  if (!file_) return platform::Status::error("cannot write " + file.string());
  write_failed_ = std::fputs("t_s,order,group_rank,fixed_groups,viewpoint_x,viewpoint_y,viewpoint_z,target_x,target_y,target_z\n", file_.get()) < 0;
  return platform::Status::ok();
}

void RouteTargetsRecord::add(platform::Nanos now, const planning::GlobalPlanningStage& stage) {
  if (!file_) return;
  const planning::GlobalPlan& plan = stage.last_plan();
  const auto& covered = stage.planner().last_covered();
  // Flight order of each viewpoint; -1: chosen but not routed (it should not happen).
  std::vector<int> order(plan.viewpoints.size(), -1);
  for (std::size_t k = 0; k < plan.route.order.size(); ++k)
    if (plan.route.order[k] < order.size()) order[plan.route.order[k]] = int(k);
  // Each viewpoint's group's place in the group sequence (of which the first fixed_groups, the
  // kept lead's and the matched ones of Eq. 12, were not ordered by this cycle's ATSP).
  std::vector<int> group_rank(plan.viewpoints.size(), -1);
  for (std::size_t k = 0; k < plan.route.group_sequence.size(); ++k) {
    const std::uint32_t g = plan.route.group_sequence[k];
    if (g >= plan.route.groups.size()) continue;
    for (std::uint32_t v : plan.route.groups[g].members)
      if (v < group_rank.size()) group_rank[v] = int(k);
  }
  const int fixed_groups = int(plan.route.fixed_groups);
  const double t_s = std::chrono::duration<double>(now).count();
  for (std::size_t v = 0; v < plan.viewpoints.size() && v < covered.size(); ++v) {
    const Eigen::Vector3f& vp = plan.viewpoints[v].position;
    for (const Eigen::Vector3f& p : covered[v])
      if (std::fprintf(file_.get(), "%.1f,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", t_s, order[v], group_rank[v], fixed_groups,
                       double(vp.x()), double(vp.y()),
                       double(vp.z()), double(p.x()), double(p.y()), double(p.z())) < 0)
        write_failed_ = true;
  }
}

platform::Status RouteTargetsRecord::close() {
  if (!file_) return platform::Status::ok();
  if (std::fflush(file_.get()) != 0) write_failed_ = true;
  file_.reset();
  if (write_failed_) return platform::Status::error("writing " + path_.string() + " failed");
  return platform::Status::ok();
}

}  // namespace flyco::sim_app
