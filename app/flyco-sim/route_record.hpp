// SPDX-License-Identifier: Apache-2.0
#pragma once
// What each global planning cycle decided, for `routes.csv` in the delivery: how many viewpoints
// the route has, how many were carried over from the last cycle (Eq. 11) and how many leading
// groups were matched to its sequence (Eq. 12), and where the route's first viewpoint is. A
// researcher reads route consistency off it: a first viewpoint that jumps from cycle to cycle
// is a route the drone never finishes. Written by the global thread only, read after the
// threads stopped; capacity reserved up front so recording never allocates.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "flyco/planning/global_planner.hpp"
#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::sim_app {

class RouteRecord {
 public:
  struct Cycle {
    float t_s = 0;
    std::uint32_t viewpoints = 0, reused = 0, groups = 0, matched = 0;
    // The mesh's coverage targets: all, those not yet observed, and of those the ones a safe
    // viewpoint can see (the route covers exactly these).
    std::uint32_t surface_targets = 0, open_targets = 0, coverable_targets = 0;
    std::uint32_t missed_targets = 0, written_off_cells = 0;  // see planning::MissedTargetRecord
    std::uint32_t legs_over_mesh = 0, legs_through_mesh = 0;  // see planning::GlobalRoute
    std::uint32_t unreachable_viewpoints = 0;  // see planning::CycleStats::unreachable
    Eigen::Vector3f drone = Eigen::Vector3f::Zero();
    Eigen::Vector3f first_viewpoint = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    float route_time_s = 0;  // the route's flight time by the planner's cost model
    // Where the last cycle's first viewpoint is in this route's order (0: still first), -1 when
    // it is gone: covered on the way, no longer safe, or not carried over.
    int previous_first_at = -1;
    planning::LeadOutcome lead = planning::LeadOutcome::kNoLead;  // what became of the last first viewpoint
  };
  // Per outcome, how many cycles found the last route's first viewpoint so.
  struct LeadCounts {
    std::size_t kept = 0, reached = 0, nothing_left = 0, unsafe = 0;
  };
  explicit RouteRecord(std::size_t capacity) { cycles_.reserve(capacity); }

  // Global thread, after a cycle that produced `plan`.
  void add(platform::Nanos now, const planning::GlobalPlan& plan, const Eigen::Vector3f& drone);
  const std::vector<Cycle>& cycles() const { return cycles_; }
  LeadCounts lead_counts() const;
  platform::Status write_csv(const std::filesystem::path& file) const;

 private:
  std::vector<Cycle> cycles_;
};

// The index in `plan`'s flight order of the viewpoint at `position` (within 1 cm), -1 if none.
int place_in_route(const planning::GlobalPlan& plan, const Eigen::Vector3f& position);

}  // namespace flyco::sim_app
