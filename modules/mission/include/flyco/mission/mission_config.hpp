// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mission's limits, as one parameter block ("mission", see mission_params.hpp). Times in
// seconds, fractions 0..1, lengths in metres. Zero turns an optional limit off where noted.
#include <cstddef>
#include <cstdint>

#include "flyco/platform/status.hpp"

namespace flyco::mission {

// The predictions the windowed completion keeps (MissionConfig::completion_window_s, at most
// 120 s): predictions come about once a second.
inline constexpr std::size_t kCompletionWindowPredictions = 128;

struct MissionConfig {
  // Completion (issue: "the predicted surface is covered to a threshold and the prediction has
  // stopped changing, or nothing reachable is left to see").
  // Share of the predicted surface seen (by two images, as the paper's completeness counts).
  // Above the 95 % the evaluation asks for: the onboard measure reads a few percent over the
  // truth (marks reach a cell around; the prediction is not the true surface). On the shed
  // (seed 1) 0.95 ended the scan at 96.3 % onboard with a corner unseen, 94.2 % evaluated;
  // 0.98 flew on to it, 99.7 % evaluated, 6 s longer. 0.97 with the windowed completion below
  // and the camera record counting only delivered images of mapped surface (issue 8, session
  // 39): the shed's and the fire station's worst seeds 97.0 % and 95.3 % evaluated.
  double coverage_threshold = 0.97;
  // Change between successive predictions counted as none: planning::surface_change, the mean
  // distance between the two surfaces (an unchanged one reads 0). Below the camera record's
  // 0.35 m cell, so that a settled prediction keeps the marks of what was seen; on the default
  // scene ours reads 0.05 / 0.12 / 0.23 m (p10 / median / p90) mid-scan.
  double settled_change_m = 0.2;
  std::int64_t settled_predictions = 3;  // that many successive unchanged predictions: settled
  // Above 0 (the default since session 39): the best coverage any prediction of the last
  // completion_window_s reached, and settled_predictions unchanged ones among them (not
  // necessarily successive). 0: completion reads the newest prediction (the rule above). On the fire station every other
  // prediction holds the hollow rooms seen through the doors (5,000-7,000 more targets, which
  // no viewpoint sees) and reads 0.6-0.7 where the next reads 0.97; the newest-only rule waited
  // for three unchanged in a row, 20-50 s after the truth passed 98 % (issue 8's note,
  // session 36). At most kCompletionWindowPredictions predictions count.
  double completion_window_s = 10;
  // Or saturated (the paper's "coverage saturated under its own stopping rule"): at least
  // saturated_coverage seen, and no new best saturation_gain over the last in
  // saturation_window_s (falls do not count: see MissionStateMachine::scanning). The last
  // percent or two can be out of reach (eaves seen only from below): on the house row ours
  // hovered at 96-97 % with a few viewpoints left, each given up and planned again, past 500 s.
  // 0.96: at 0.95 (with the best-only clock) the house row ended at 95.3 % onboard, 89.4 %
  // evaluated; the onboard measure reads 3-6 points over the evaluation there.
  double saturated_coverage = 0.96;
  double saturation_gain = 0.005;
  double saturation_window_s = 60;
  double nothing_reachable_s = 5;     // no viewpoint left for this long (rides out a replan)
  double target_search_s = 60;        // scanning without the target in the map for this long: return
  double takeoff_timeout_s = 30;      // prompt accepted to airborne
  double max_scan_s = 900;            // scanning longer than this: return (lands within the
                                      // paper's 1,500 s success limit with time to spare)

  // Failsafes.
  double battery_return_reserve = 0.25;  // below it: return
  double battery_critical = 0.10;        // below it: land where it is
  double lidar_timeout_s = 0.5;          // no scan: land where it is (obstacles unseen)
  double camera_timeout_s = 2.0;         // no frame: return (flying is safe, scanning pointless)
  double telemetry_timeout_s = 0.5;      // no valid flight-controller state: land
  double link_carry_on_s = 60;           // link down: scan on with the onboard predictor this long,
  double link_hold_s = 30;               // then hover this long waiting for it, then return
  double planner_hover_s = 5;            // no safe trajectory: hover this long, then return (and land
                                         // if the way home has none for this long either)
  double planner_recover_s = 1;          // a safe trajectory this long ends the hover
  double planner_hold_max_s = 60;        // viewpoints given up restart that hover's clock while the
                                         // hover is younger than this
  double geofence_radius_m = 0;          // horizontal distance from take-off; 0: no fence
  double geofence_max_height_m = 0;      // above take-off; 0: no ceiling
  double home_radius_m = 1.5;            // this close (horizontally) above take-off counts as home
  // The way home must get somewhere: a return that comes no return_progress_m closer (horizontally)
  // to the take-off point than it has been for return_progress_s lands where it is. Without it a
  // planner that keeps finding short trajectories which end short of home (a home point it cannot
  // reach, an optimiser that fails on most cycles) hovers until the battery is critical.
  double return_progress_m = 1.0;
  double return_progress_s = 60;
};

// Checks what the parameter ranges cannot: relations between fields. The error names them.
platform::Status validate(const MissionConfig& c);

}  // namespace flyco::mission
