// SPDX-License-Identifier: Apache-2.0
#pragma once
// The human half of the mission report: PNG plots drawn by gnuplot (Debian's gnuplot-nox) from
// data files written next to them, and a short Markdown summary that links them. report.json
// holds the same figures for machines.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "delivery_evaluation.hpp"
#include "latency_record.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::sim_app {

// The timeline flyco-sim writes during the flight (timeline.csv), one row per 0.5 s.
inline constexpr const char* kTimelineHeader = "t_s,state,x,y,z,speed_mps,camera_seen,onboard_estimate,predictions,viewpoints_left,images,route_cycle,next_viewpoint_x,next_viewpoint_y,next_viewpoint_z,prediction_change_m,local_plans,local_failures,local_held,local_brakes,plan_speed_mps,plan_viewpoints,plan_time_ratio,plan_binding";

struct PlotInputs {
  std::filesystem::path timeline_csv;
  std::vector<Eigen::Vector3f> target_points;  // the true surface, for the trajectory views
  std::vector<Eigen::Vector3f> missed_points;  // the true surface's cells the delivery did not recall
  std::vector<TimedValue> observed;            // completeness from the delivered images
  std::vector<TimedValue> predicted;           // the predictions' shape completeness
  const std::vector<LatencyRecord::Sample>* global_ms = nullptr;
  const std::vector<LatencyRecord::Sample>* local_ms = nullptr;
};

// Writes plots/ under `out` (trajectory_top.png, trajectory_side.png, completeness.png,
// speed.png, latency.png, with their data and the gnuplot script). An error when gnuplot is
// missing or fails names what and where (its log is plots/gnuplot.log).
platform::Status write_plots(const std::filesystem::path& out, const PlotInputs& in);
inline const std::vector<std::string> kPlotFiles{"trajectory_top.png", "trajectory_side.png", "completeness.png", "speed.png",
                                                 "latency.png"};

// report.md: a title, a table of (label, value) rows, notes, and the plots when they exist.
void write_markdown_summary(const std::filesystem::path& out, const std::string& title,
                            const std::vector<std::pair<std::string, std::string>>& rows, const std::vector<std::string>& notes);

}  // namespace flyco::sim_app
