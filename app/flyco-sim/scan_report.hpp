// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scan mission's report: report.json (every figure, the stages' counters, the mission's
// events) and report.md (the summary a person reads first, with the plots).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "delivery_evaluation.hpp"
#include "flyco/mission/mission_state_machine.hpp"
#include "lockstep_stack.hpp"
#include "route_record.hpp"
#include "scan_loop.hpp"
#include "sim_ground_link.hpp"

namespace flyco::sim_app {

struct ScanReport {
  std::string scene, result, outcome, collided_with;
  std::uint64_t seed = 0;
  std::string method;
  bool success = false;          // landed, no contact within 0.55 m, within 1500 s
  double flight_s = 0, simulated_s = 0, wall_s = 0;
  double completeness = 0;       // the paper's measure from the delivered images
  std::size_t surface_cells = 0;
  MissedShares missed;           // the cells the delivery did not recall
  std::size_t images = 0;
  std::uint64_t image_bytes = 0;
  double camera_seen = 0;        // share of the surface the camera saw once (live evaluator)
  double onboard_estimate = 0;   // the mission's own coverage of its predicted surface
  double final_prediction = 0;   // shape completeness of the last prediction
  // m, median of planning::surface_change between successive predictions (NaN: fewer than two): how far
  // the predicted surface moves from one second to the next.
  double prediction_change_m = std::nan("");
  // m, to any object while airborne; NaN: never airborne. The search stops at
  // kClearanceSearch: a value of it means "at least that".
  double min_clearance = 0, battery = 0;
  std::vector<std::string> delivery_problems;
  RouteRecord::LeadCounts leads;  // what became of each route's first viewpoint by the next cycle
  // The unseen obstacles over the clearance grid's exports: how often the blind ceiling (the
  // inverted LiDAR's) and the blind floor stood in for what was never scanned, and how large.
  struct UnseenTally {
    std::uint64_t exports = 0, with_ceiling = 0, with_floor = 0;
    std::size_t ceiling_seeds_max = 0, floor_seeds_max = 0, predicted_seeds_max = 0;
    void add(std::size_t predicted, std::size_t floor, std::size_t ceiling) {
      ++exports;
      with_ceiling += ceiling > 0;
      with_floor += floor > 0;
      ceiling_seeds_max = std::max(ceiling_seeds_max, ceiling);
      floor_seeds_max = std::max(floor_seeds_max, floor);
      predicted_seeds_max = std::max(predicted_seeds_max, predicted);
    }
  } unseen;
};

constexpr double kClearanceSearch = 5.0;  // m

// `s` as a JSON string literal (quotes, backslashes and control characters escaped).
std::string json_string(const std::string& s);

void write_scan_report(const std::filesystem::path& out, const ScanReport& r, const ScanLoop& scan, LockstepStack& stack,
                       const SimGroundLink& link, const mission::MissionStateMachine& machine);

}  // namespace flyco::sim_app
