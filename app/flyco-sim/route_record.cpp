// SPDX-License-Identifier: Apache-2.0
#include "route_record.hpp"

#include <fstream>

namespace flyco::sim_app {

int place_in_route(const planning::GlobalPlan& plan, const Eigen::Vector3f& position) {
  for (std::size_t k = 0; k < plan.route.order.size(); ++k)
    if ((plan.viewpoints[plan.route.order[k]].position - position).squaredNorm() < 1e-4F) return int(k);
  return -1;
}

void RouteRecord::add(platform::Nanos now, const planning::GlobalPlan& plan, const Eigen::Vector3f& drone) {
  if (cycles_.size() == cycles_.capacity()) return;
  Cycle c;
  c.t_s = float(platform::to_seconds(now));
  c.viewpoints = std::uint32_t(plan.route.order.size());
  c.reused = std::uint32_t(plan.stats.reused);
  c.groups = std::uint32_t(plan.route.groups.size());
  c.matched = std::uint32_t(plan.stats.matched);
  c.surface_targets = std::uint32_t(plan.stats.surface_targets);
  c.open_targets = std::uint32_t(plan.stats.targets);
  c.coverable_targets = std::uint32_t(plan.stats.coverable);
  c.missed_targets = std::uint32_t(plan.stats.missed);
  c.written_off_cells = std::uint32_t(plan.stats.written_off_cells);
  c.legs_over_mesh = std::uint32_t(plan.route.legs_over_mesh);
  c.legs_through_mesh = std::uint32_t(plan.route.legs_through_mesh);
  c.unreachable_viewpoints = std::uint32_t(plan.stats.unreachable);
  c.drone = drone;
  if (!plan.route.order.empty()) c.first_viewpoint = plan.viewpoints[plan.route.order.front()].position;
  c.route_time_s = float(plan.route.flight_time);
  c.lead = plan.stats.lead;
  if (!cycles_.empty() && cycles_.back().first_viewpoint.allFinite())
    c.previous_first_at = place_in_route(plan, cycles_.back().first_viewpoint);
  cycles_.push_back(c);
}

RouteRecord::LeadCounts RouteRecord::lead_counts() const {
  LeadCounts n;
  for (const Cycle& c : cycles_) {
    switch (c.lead) {
      case planning::LeadOutcome::kNoLead: break;
      case planning::LeadOutcome::kKept: ++n.kept; break;
      case planning::LeadOutcome::kReached: ++n.reached; break;
      case planning::LeadOutcome::kNothingLeft: ++n.nothing_left; break;
      case planning::LeadOutcome::kUnsafe: ++n.unsafe; break;
    }
  }
  return n;
}

platform::Status RouteRecord::write_csv(const std::filesystem::path& file) const {
  std::ofstream out(file);
  out << "t_s,viewpoints,reused,groups,matched,drone_x,drone_y,drone_z,first_viewpoint_x,first_viewpoint_y,first_viewpoint_z,"
         "route_time_s,previous_first_at,lead,surface_targets,open_targets,coverable_targets,missed_targets,written_off_cells,legs_over_mesh,legs_through_mesh,"
         "unreachable_viewpoints\n";
  for (const Cycle& c : cycles_) {
    out << c.t_s << ',' << c.viewpoints << ',' << c.reused << ',' << c.groups << ',' << c.matched << ',' << c.drone.x() << ','
        << c.drone.y() << ',' << c.drone.z() << ',';
    if (c.first_viewpoint.allFinite())
      out << c.first_viewpoint.x() << ',' << c.first_viewpoint.y() << ',' << c.first_viewpoint.z();
    else
      out << ",,";
    out << ',' << c.route_time_s << ',' << c.previous_first_at << ',' << planning::to_string(c.lead) << ',' << c.surface_targets << ','
        << c.open_targets << ',' << c.coverable_targets << ',' << c.missed_targets << ',' << c.written_off_cells << ',' << c.legs_over_mesh << ','
        << c.legs_through_mesh << ',' << c.unreachable_viewpoints << '\n';
  }
  out.close();
  if (!out) return platform::Status::error("routes record: cannot write " + file.string());
  return platform::Status::ok();
}

}  // namespace flyco::sim_app
