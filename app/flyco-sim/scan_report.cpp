// SPDX-License-Identifier: Apache-2.0
#include "scan_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "mission_report.hpp"

namespace flyco::sim_app {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A JSON number, or null for NaN (a figure the run has none of).
std::string number_or_null(double v, int digits) { return std::isnan(v) ? std::string("null") : fixed(v, digits); }

// The closest approach in words: never airborne, at least the search range, or the figure.
std::string closest_text(double m) {
  if (std::isnan(m)) return "none (never airborne)";
  if (m >= kClearanceSearch) return "at least " + fixed(kClearanceSearch, 2) + " m";
  return fixed(m, 2) + " m";
}

// The mapping thread's CPU time per 10 Hz cycle on this host (lockstep charges the clock a
// fixed time, so these are the only real figures): all of it; the simulator's rendering of
// each camera frame (not the onboard computer's work); the cross-modal refinement (with the
// simulated segmenter in place of the GPU's); and the local planner's clearance grid (export
// and unseen obstacles). The rest is the mapping stage's own: scans, occupancy, ESDF.
std::string mapping_thread_json(const LockstepStack& stack) {
  const std::uint64_t cycles = stack.mapping_loop_stats().cycles;
  const auto mean_ms = [&](std::int64_t sum_ns) { return fixed(1e-6 * double(sum_ns) / double(std::max<std::uint64_t>(1, cycles)), 2); };
  const auto ms = [](std::int64_t ns) { return fixed(1e-6 * double(ns), 2); };
  const CpuTally none;
  const SimPerception* p = stack.perception();
  const CpuTally& render = p != nullptr ? p->render_cpu() : none;
  const CpuTally& refine = p != nullptr ? p->refine_cpu() : none;
  return "{\"cycles\": " + std::to_string(cycles) + ", \"cpu_mean_ms\": " + mean_ms(stack.mapping_cpu_sum_ns()) +
         ", \"cpu_max_ms\": " + ms(stack.mapping_cpu_max_ns()) + ", \"camera_render_mean_ms\": " + mean_ms(render.sum_ns()) +
         ", \"refinement_mean_ms\": " + mean_ms(refine.sum_ns()) + ", \"refinement_max_ms\": " + ms(refine.max_ns()) +
         ", \"clearance_grid_mean_ms\": " + mean_ms(stack.local_flight() != nullptr ? stack.local_flight()->export_cpu_sum_ns() : 0) + "}";
}

}  // namespace

void write_scan_report(const std::filesystem::path& out, const ScanReport& r, const ScanLoop& scan, LockstepStack& stack,
                       const SimGroundLink& link, const mission::MissionStateMachine& machine) {
  const prediction::PredictionClientStats& ps = scan.client().stats();
  const hal::LidarCounters lidar = stack.lidar().counters();
  const planning::GlobalStageStats& gs = scan.stage().stats();
  const planning::LocalStageStats& ls = stack.local_flight()->planner().stats();
  const mapping::MappingStage& mapped = *stack.mapping();
  std::ofstream report(out / "report.json");
  report << "{\n  \"scene\": " << json_string(r.scene) << ",\n  \"seed\": " << r.seed << ",\n  \"method\": " << json_string(r.method) << ",\n  \"flight\": \"scan mission\",\n"
         << "  \"result\": " << json_string(r.result) << ",\n"
         << "  \"outcome\": " << json_string(r.outcome) << ",\n"
         << "  \"success\": " << (r.success ? "true" : "false") << ",\n"
         << "  \"flight_time_s\": " << r.flight_s << ",\n  \"simulated_s\": " << r.simulated_s << ",\n  \"wall_s\": " << r.wall_s << ",\n"
         << "  \"completeness\": " << r.completeness << ",\n"
         << "  \"completeness_definition\": \"0.05 m cells of the true surface a camera at or above 1 m could see, seen by >= 2 delivered images, <= 70 deg incidence, within the camera range\",\n"
         << "  \"surface_cells\": " << r.surface_cells << ",\n"
         << "  \"missed\": {\"share\": " << r.missed.all << ", \"facing_up\": " << r.missed.facing_up << ", \"facing_side\": " << r.missed.facing_side
         << ", \"facing_down\": " << r.missed.facing_down << ", \"seen_once\": " << r.missed.seen_once << "},\n"
         << "  \"images\": " << r.images << ",\n  \"image_bytes\": " << r.image_bytes << ",\n"
         << "  \"camera_seen\": " << r.camera_seen << ",\n"
         << "  \"coverage_onboard_estimate\": " << r.onboard_estimate << ",\n"
         << "  \"final_prediction_completeness\": " << r.final_prediction << ",\n"
         << "  \"prediction_change_median_m\": " << number_or_null(r.prediction_change_m, 3) << ",\n"
         << "  \"closest_approach_m\": " << number_or_null(r.min_clearance, 3)
         << ", \"closest_approach_searched_to_m\": " << kClearanceSearch << ",\n"
         << "  \"collided_with\": " << json_string(r.collided_with) << ",\n"
         << "  \"battery_left\": " << r.battery << ",\n"
         << "  \"delivery_problems\": [";
  for (std::size_t i = 0; i < r.delivery_problems.size(); ++i) report << (i ? ", " : "") << json_string(r.delivery_problems[i]);
  report << "],\n"
         << "  \"prediction\": {\"requests\": " << ps.requests_sent << ", \"ground_answers\": " << ps.responses_accepted
         << ", \"onboard_runs\": " << ps.fallback_runs << ", \"timeouts\": " << ps.timeouts << ", \"to_fallback\": " << ps.switches_to_fallback
         << ", \"to_ground\": " << ps.switches_to_ground << ", \"link_lost_messages\": " << link.lost() << "},\n"
         << "  \"global_planner\": {\"cycles\": " << gs.cycles << ", \"failures\": " << gs.failures << ", \"max_ms\": " << gs.max_ms
         << ", \"first_viewpoint_next_cycle\": {\"kept_first\": " << r.leads.kept << ", \"reached\": " << r.leads.reached
         << ", \"seen_on_the_way\": " << r.leads.nothing_left << ", \"unsafe\": " << r.leads.unsafe << "}},\n"
         << "  \"local_planner\": {\"cycles\": " << ls.cycles << ", \"failures\": " << ls.failures << ", \"brakes\": " << ls.brakes
         << ", \"viewpoints_passed\": " << ls.viewpoints_passed << ", \"viewpoints_given_up\": " << ls.unreachable.total
         << ", \"max_ms\": " << ls.max_ms << "},\n"
         << "  \"mapping\": {\"scans\": " << mapped.counters().scans << ", \"target_voxels\": " << mapped.targets().voxel_count()
         << ", \"ring_drops\": " << stack.mapping_drops()
         // The local planner's grid: export plus the unseen obstacles, on the mapping thread.
         << ", \"clearance_export_max_ms\": " << (stack.local_flight() != nullptr ? 1e-6 * double(stack.local_flight()->export_cpu_max_ns()) : 0.0)
         << ", \"thread\": " << mapping_thread_json(stack) << ", \"unseen_obstacles\": {\"exports\": " << r.unseen.exports
         << ", \"with_ceiling\": " << r.unseen.with_ceiling << ", \"ceiling_seeds_max\": " << r.unseen.ceiling_seeds_max
         << ", \"with_floor\": " << r.unseen.with_floor << ", \"floor_seeds_max\": " << r.unseen.floor_seeds_max
         << ", \"predicted_seeds_max\": " << r.unseen.predicted_seeds_max << "}},\n"
         << "  \"lidar\": {\"packets\": " << lidar.packets << ", \"lost\": " << lidar.lost << ", \"crc_errors\": " << lidar.crc_errors
         << ", \"malformed\": " << lidar.malformed << "},\n"
         << "  \"events\": [\n";
  for (std::uint64_t i = machine.first_event(); i < machine.event_count(); ++i) {
    const mission::MissionEvent& e = machine.event(i);
    report << "    {\"t_s\": " << platform::to_seconds(e.t) << ", \"from\": \"" << mission::to_string(e.from) << "\", \"to\": \""
           << mission::to_string(e.to) << "\", \"reason\": \"" << mission::to_string(e.reason) << "\"}"
           << (i + 1 < machine.event_count() ? "," : "") << "\n";
  }
  report << "  ]\n}\n";

  std::vector<std::pair<std::string, std::string>> rows{
      {"Result", r.result + " (" + r.outcome + ")" + (r.success ? ", success" : ", not a success")},
      {"Flight time (take-off to landing)", fixed(r.flight_s, 1) + " s"},
      {"Information completeness", fixed(100 * r.completeness, 1) + " % of " + std::to_string(r.surface_cells) + " cells (0.05 m)"},
      {"Not recalled, by facing", fixed(100 * r.missed.all, 1) + " % of the cells: " + fixed(100 * r.missed.facing_up, 1) + " facing up, " +
                                      fixed(100 * r.missed.facing_side, 1) + " to the side, " + fixed(100 * r.missed.facing_down, 1) +
                                      " facing down; " + fixed(100 * r.missed.seen_once, 1) + " seen by one image only (plots: black)"},
      {"Delivered images", std::to_string(r.images) + " (" + fixed(double(r.image_bytes) / 1e6, 1) + " MB)"},
      {"Last prediction's shape completeness", fixed(100 * r.final_prediction, 1) + " %"},
      {"Predicted surface movement, one prediction to the next", std::isnan(r.prediction_change_m) ? std::string("none") : fixed(r.prediction_change_m, 2) + " m (median mean distance between the two surfaces)"},
      {"Onboard coverage estimate", fixed(100 * r.onboard_estimate, 1) + " % of the predicted surface"},
      {"Closest approach to any object", closest_text(r.min_clearance)},
      {"Viewpoints flown through", std::to_string(ls.viewpoints_passed) + " (" + std::to_string(ls.unreachable.total) + " given up; local planner braked " +
                                       std::to_string(ls.brakes) + " times)"},
      {"Next viewpoint, one planning cycle later", "still first " + std::to_string(r.leads.kept) + ", reached " + std::to_string(r.leads.reached) +
                                                   ", seen on the way " + std::to_string(r.leads.nothing_left) + ", no longer safe " +
                                                   std::to_string(r.leads.unsafe)},
      {"Predictions", std::to_string(ps.responses_accepted) + " from the ground station, " + std::to_string(ps.fallback_runs) + " onboard"},
      {"Battery left", fixed(100 * r.battery, 0) + " %"},
      {"Simulated / wall time", fixed(r.simulated_s, 1) + " s / " + fixed(r.wall_s, 1) + " s"},
  };
  std::vector<std::string> notes;
  if (!r.collided_with.empty()) notes.push_back("Collided with " + r.collided_with + ".");
  for (const std::string& p : r.delivery_problems) notes.push_back("Delivery problem: " + p);
  notes.push_back("Completeness: a 0.05 m cell of the true target surface counts when at least two delivered images see it in line of "
                  "sight, within the camera range, at no more than 70 degrees incidence (paper, 'Comparisons with State-of-the-Art Methods').");
  write_markdown_summary(out, "FlyCo scan mission: " + r.scene, rows, notes);
}

}  // namespace flyco::sim_app
