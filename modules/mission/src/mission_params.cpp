// SPDX-License-Identifier: Apache-2.0
#include "flyco/mission/mission_params.hpp"

#include <string>

namespace flyco::mission {

platform::Status validate(const MissionConfig& c) {
  if (!(c.battery_critical < c.battery_return_reserve))
    return platform::Status::error("mission: battery_critical (" + std::to_string(c.battery_critical) +
                                   ") must be below battery_return_reserve (" + std::to_string(c.battery_return_reserve) + ")");
  if (!(c.planner_recover_s < c.planner_hover_s))
    return platform::Status::error("mission: planner_recover_s (" + std::to_string(c.planner_recover_s) +
                                   ") must be below planner_hover_s (" + std::to_string(c.planner_hover_s) + ")");
  if (c.geofence_radius_m > 0 && !(c.home_radius_m < c.geofence_radius_m))
    return platform::Status::error("mission: home_radius_m (" + std::to_string(c.home_radius_m) +
                                   ") must be inside geofence_radius_m (" + std::to_string(c.geofence_radius_m) + ")");
  return platform::Status::ok();
}

MissionParams::MissionParams() {
  const MissionConfig d;
  auto& b = block_;
  b.add_double("coverage_threshold", config.coverage_threshold, d.coverage_threshold, 0.05, 1.0, "",
               "Share of the predicted surface seen at which scanning may end (with the prediction settled).");
  b.add_double("settled_change_m", config.settled_change_m, d.settled_change_m, 0.0, 10.0, "m",
               "Mean distance between successive predicted surfaces below which the prediction counts as unchanged.");
  b.add_int("settled_predictions", config.settled_predictions, d.settled_predictions, 1, 100, "predictions",
               "Successive unchanged predictions after which the prediction counts as settled.");
  b.add_double("completion_window_s", config.completion_window_s, d.completion_window_s, 0.0, 120.0, "s",
               "0: completion reads the newest prediction; above 0, the best coverage of the predictions within this window, with settled_predictions of them unchanged.");
  b.add_double("saturated_coverage", config.saturated_coverage, d.saturated_coverage, 0.05, 1.0, "",
               "Share of the predicted surface seen above which scanning ends once the coverage stops rising.");
  b.add_double("saturation_gain", config.saturation_gain, d.saturation_gain, 0.0, 0.5, "",
               "Rise in coverage that counts as progress for the saturation rule.");
  b.add_double("saturation_window_s", config.saturation_window_s, d.saturation_window_s, 1.0, 3600.0, "s",
               "How long the coverage may go without saturation_gain more before scanning ends as saturated.");
  b.add_double("nothing_reachable_s", config.nothing_reachable_s, d.nothing_reachable_s, 0.0, 600.0, "s",
               "How long the route must hold no viewpoint before scanning ends as nothing reachable is left.");
  b.add_double("target_search_s", config.target_search_s, d.target_search_s, 1.0, 3600.0, "s",
               "Scanning time without the target in the map after which the drone returns (target never found).");
  b.add_double("takeoff_timeout_s", config.takeoff_timeout_s, d.takeoff_timeout_s, 1.0, 600.0, "s",
               "From the accepted prompt to airborne; longer ends the mission (take-off failed).");
  b.add_double("max_scan_s", config.max_scan_s, d.max_scan_s, 10.0, 36000.0, "s",
               "Scanning time (pauses not counted) after which the drone returns whatever it has covered.");
  b.add_double("battery_return_reserve", config.battery_return_reserve, d.battery_return_reserve, 0.05, 0.9, "",
               "Battery fraction below which the drone stops scanning and returns.");
  b.add_double("battery_critical", config.battery_critical, d.battery_critical, 0.0, 0.5, "",
               "Battery fraction below which the drone lands where it is.");
  b.add_double("lidar_timeout_s", config.lidar_timeout_s, d.lidar_timeout_s, 0.1, 10.0, "s",
               "No LiDAR scan for this long while airborne: obstacles are unseen, land where it is.");
  b.add_double("camera_timeout_s", config.camera_timeout_s, d.camera_timeout_s, 0.1, 60.0, "s",
               "No camera frame for this long while scanning: return.");
  b.add_double("telemetry_timeout_s", config.telemetry_timeout_s, d.telemetry_timeout_s, 0.05, 10.0, "s",
               "No valid, finite flight-controller telemetry for this long while airborne: land.");
  b.add_double("link_carry_on_s", config.link_carry_on_s, d.link_carry_on_s, 0.0, 3600.0, "s",
               "Ground link down: scanning goes on with the onboard predictor for this long, then the drone hovers.");
  b.add_double("link_hold_s", config.link_hold_s, d.link_hold_s, 0.0, 3600.0, "s",
               "After link_carry_on_s, hover this long waiting for the link, then return.");
  b.add_double("planner_hover_s", config.planner_hover_s, d.planner_hover_s, 0.0, 600.0, "s",
               "No safe trajectory: hover this long waiting for one, then return (and land where it is if the way home has none for this long).");
  b.add_double("planner_recover_s", config.planner_recover_s, d.planner_recover_s, 0.0, 60.0, "s",
               "A hover for want of a safe trajectory ends once the planner has had one for this long.");
  b.add_double("planner_hold_max_s", config.planner_hold_max_s, d.planner_hold_max_s, 0.0, 3600.0, "s",
               "Each viewpoint the local planner gives up during such a hover restarts its planner_hover_s, while the hover is younger than this.");
  b.add_double("geofence_radius_m", config.geofence_radius_m, d.geofence_radius_m, 0.0, 100000.0, "m",
               "Horizontal distance from the take-off point beyond which the drone returns; 0: no fence.");
  b.add_double("geofence_max_height_m", config.geofence_max_height_m, d.geofence_max_height_m, 0.0, 10000.0, "m",
               "Height above the take-off point beyond which the drone returns; 0: no ceiling.");
  b.add_double("home_radius_m", config.home_radius_m, d.home_radius_m, 0.1, 100.0, "m",
               "Horizontal distance from the take-off point at which a return counts as arrived.");
  b.add_double("return_progress_m", config.return_progress_m, d.return_progress_m, 0.1, 100.0, "m",
               "How much closer (horizontally) to the take-off point a return must come within return_progress_s.");
  b.add_double("return_progress_s", config.return_progress_s, d.return_progress_s, 5.0, 3600.0, "s",
               "A return that comes no return_progress_m closer to the take-off point for this long lands where it is.");
}

}  // namespace flyco::mission
