// SPDX-License-Identifier: Apache-2.0
#include "mission_report.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <system_error>

#include "flyco/platform/child_process.hpp"

namespace flyco::sim_app {
namespace {

namespace fs = std::filesystem;

template <class Rows>
void write_series(const fs::path& path, const Rows& rows) {
  std::ofstream out(path);
  for (const auto& r : rows) out << r.first << " " << r.second << "\n";
}

// gnuplot script: one PNG per view. Timeline columns as in kTimelineHeader. The missed cells
// are drawn over the surface when there are any (gnuplot refuses an empty file).
// A gnuplot single-quoted string: a quote inside is written twice.
std::string gnuplot_quoted(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string script(const std::string& timeline, bool any_missed) {
  const std::string tl = gnuplot_quoted(timeline);
  const auto missed = [&](const char* columns) {
    return any_missed ? std::string("'missed_points.csv' using ") + columns +
                            " with points pt 7 ps 0.25 lc rgb '#202020' title 'not recalled (fewer than 2 images)', "
                      : std::string();
  };
  return "set datafile separator ','\n"
         "set terminal pngcairo size 900,700 font 'sans,10'\n"
         "set grid\n"
         "set key outside bottom center horizontal\n"
         // Trajectory from above and from the side, over the target's true surface.
         "set output 'trajectory_top.png'\n"
         "set title 'Trajectory over the target (top view)'\nset xlabel 'x east (m)'\nset ylabel 'y north (m)'\nset size ratio -1\n"
         "plot 'target_points.csv' using 1:2 with dots lc rgb '#b04a2e' title 'target surface', " + missed("1:2") + tl +
         " using 3:4 every ::1 with lines lw 2 lc rgb '#1f5fbf' title 'flight'\n"
         "set output 'trajectory_side.png'\n"
         "set title 'Trajectory over the target (side view, from the south)'\nset ylabel 'z up (m)'\n"
         "plot 'target_points.csv' using 1:3 with dots lc rgb '#b04a2e' title 'target surface', " + missed("1:3") + tl +
         " using 3:5 every ::1 with lines lw 2 lc rgb '#1f5fbf' title 'flight'\n"
         "set size noratio\nset size 1,1\nset terminal pngcairo size 900,500 font 'sans,10'\n"
         // Completeness over time: what the delivered images recall, and how much of the true
         // surface each prediction reaches (the paper's Fig. 'information completeness').
         "set datafile separator whitespace\n"
         "set output 'completeness.png'\n"
         "set title 'Information completeness over time'\nset xlabel 'time (s)'\nset ylabel 'share of the true surface'\nset yrange [0:1]\n"
         "plot 'observed.dat' using 1:2 with lines lw 2 lc rgb '#2e8b57' title 'observed (>= 2 delivered images per 0.05 m cell)', "
         "'predicted.dat' using 1:2 with linespoints pt 7 ps 0.5 lc rgb '#c03030' title 'predicted surface (within 0.3 m)'\n"
         "set autoscale y\n"
         "set datafile separator ','\n"
         "set output 'speed.png'\n"
         "set title 'Speed'\nset ylabel 'speed (m/s)'\n"
         "plot " + tl + " using 1:6 every ::1 with lines lw 1.5 lc rgb '#1f5fbf' title 'speed'\n"
         "set datafile separator whitespace\n"
         "set output 'latency.png'\n"
         "set title 'Planning latency per cycle (CPU time)'\nset ylabel 'ms'\nset logscale y\n"
         "plot 'global_ms.dat' using 1:2 with points pt 7 ps 0.6 lc rgb '#c03030' title 'global planning (1 Hz)', "
         "'local_ms.dat' using 1:2 with dots lc rgb '#1f5fbf' title 'local planning (20 Hz)'\n";
}

}  // namespace

platform::Status write_plots(const fs::path& out, const PlotInputs& in) {
  const fs::path dir = out / "plots";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return platform::Status::error("report: cannot create " + dir.string() + ": " + ec.message());
  {
    std::ofstream t(dir / "target_points.csv");
    for (const Eigen::Vector3f& p : in.target_points) t << p.x() << "," << p.y() << "," << p.z() << "\n";
    std::ofstream m(dir / "missed_points.csv");
    for (const Eigen::Vector3f& p : in.missed_points) m << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  const auto as_pairs = [](const std::vector<TimedValue>& v) {
    std::vector<std::pair<double, double>> r;
    for (const TimedValue& s : v) r.emplace_back(s.t_s, s.value);
    if (r.empty()) r.emplace_back(0.0, 0.0);  // gnuplot refuses an empty file
    return r;
  };
  const auto latency_pairs = [](const std::vector<LatencyRecord::Sample>* v) {
    std::vector<std::pair<double, double>> r;
    if (v != nullptr)
      for (const auto& s : *v) r.emplace_back(s.t_s, std::max(1e-3F, s.cpu_ms));  // log scale
    if (r.empty()) r.emplace_back(0.0, 1e-3);
    return r;
  };
  write_series(dir / "observed.dat", as_pairs(in.observed));
  write_series(dir / "predicted.dat", as_pairs(in.predicted));
  write_series(dir / "global_ms.dat", latency_pairs(in.global_ms));
  write_series(dir / "local_ms.dat", latency_pairs(in.local_ms));
  std::ofstream(dir / "plots.gp") << script(fs::absolute(in.timeline_csv).string(), !in.missed_points.empty());
  platform::ChildProcess gnuplot("gnuplot", {"plots.gp"}, {(dir / "gnuplot.log").string(), {}}, dir.string());
  if (!gnuplot.spawned())
    return platform::Status::error("report: could not start gnuplot (" + std::string(std::strerror(gnuplot.spawn_error())) +
                                   "; is gnuplot-nox installed?)");
  if (const int status = gnuplot.wait(std::chrono::seconds(120)); status != 0)
    return platform::Status::error("report: gnuplot failed (exit status " + std::to_string(status) + ", -1: killed after 120 s; see " +
                                   (dir / "gnuplot.log").string() + ")");
  for (const std::string& png : kPlotFiles)
    if (!fs::exists(dir / png)) return platform::Status::error("report: gnuplot did not write " + (dir / png).string());
  return platform::Status::ok();
}

void write_markdown_summary(const fs::path& out, const std::string& title, const std::vector<std::pair<std::string, std::string>>& rows,
                            const std::vector<std::string>& notes) {
  std::ofstream md(out / "report.md");
  md << "# " << title << "\n\n| | |\n|---|---|\n";
  for (const auto& [label, value] : rows) md << "| " << label << " | " << value << " |\n";
  if (!notes.empty()) {
    md << "\n";
    for (const std::string& n : notes) md << "- " << n << "\n";
  }
  bool any = false;
  for (const std::string& png : kPlotFiles) {
    if (!std::filesystem::exists(out / "plots" / png)) continue;
    if (!any) md << "\n## Plots\n\n";
    any = true;
    md << "![" << png.substr(0, png.size() - 4) << "](plots/" << png << ")\n\n";
  }
  md << "\nDelivered with this report: `images/` with `cameras.txt`, `images.txt`, `points3D.txt` (COLMAP text model), "
        "`target.ply` (target point cloud), `prediction.ply` (the last predicted surface), `map.bt` and `map_target.bt` (OctoMap), `mission.log`, `timeline.csv`, `routes.csv` (one row per global planning cycle), `report.json`.\n";
}

}  // namespace flyco::sim_app
