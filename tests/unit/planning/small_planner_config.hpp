// SPDX-License-Identifier: Apache-2.0
#pragma once
// The global planner's configuration for the unit tests' few-metre solids: a 3 m viewing
// distance and a 6 m camera range, so that a 4 m box needs a handful of viewpoints.
#include <chrono>

#include "flyco/planning/global_planner.hpp"

namespace flyco::planning::test {

inline GlobalPlannerConfig small_planner_config() {
  GlobalPlannerConfig c;
  c.viewpoints.viewing_distance = 3.0F;
  c.camera.max_range = 6.0F;
  c.route.group_radius = 5.0F;
  c.target_spacing = 0.8F;
  // The route's searches stop at a kick count or a 20 ms clock, whichever comes first. Under a
  // sanitizer the clock comes first and the route (and what consistency keeps of it) then
  // depends on the machine's speed; with the clock out of reach every run searches the same.
  for (AtspOptions* search : {&c.route.group_order, &c.route.within_group, &c.route.refine})
    search->time_limit = std::chrono::seconds(60);
  return c;
}

}  // namespace flyco::planning::test
