// SPDX-License-Identifier: Apache-2.0
// Scenario (issue "The closed loop", item 7): the real flyco-sim binary flies one short mission
// end to end on the small scene (a shed, a pine, one seed): prompt, take-off, the closed loop,
// return, landing; it must land without contact, have covered most of the shed, and write the
// delivery folder complete (images with their COLMAP model, target cloud, map, log, report and
// plots). The scan is cut at 150 s (the mission's scan time limit, the same
// path as its own 900 s default) so that the run stays within a few minutes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double number_after(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? -1.0 : std::atof(json.c_str() + at + key.size() + 4);
}

TEST(FlycoSimMission, FliesTheSmallSceneLandsAndDelivers) {
  // A quote and a space in the delivery path: the report's gnuplot script must still find the
  // timeline (all the plots are checked below).
  const fs::path out = fs::temp_directory_path() / ("flyco-sim mission's-" + std::to_string(::getpid()));
  const fs::path log = out.string() + ".log";
  const std::string scene = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/small/scene.toml";
  flyco::test::Child sim(FLYCO_SIM_BINARY, {"--scene", scene, "--max-scan", "150", "--max-time", "400", "--out", out.string()}, log.string());
  ASSERT_TRUE(sim.spawned());
  const int status = sim.wait(std::chrono::minutes(14));
  const std::string output = read(log);
  EXPECT_EQ(status, 0) << output;
  const std::string report = read(out / "report.json");
  std::printf("%s\n", report.substr(0, report.find("\"events\"")).c_str());
  EXPECT_NE(report.find("\"result\": \"landed\""), std::string::npos) << report;
  EXPECT_EQ(report.find("\"collided_with\": \"shed\""), std::string::npos) << report;
  EXPECT_GE(number_after(report, "closest_approach_m"), 0.55) << report;
  EXPECT_NE(report.find("\"success\": true"), std::string::npos) << report;
  EXPECT_GT(number_after(report, "completeness"), 0.6) << "two delivered images saw most of the shed: " << report;
  EXPECT_GE(number_after(report, "images"), 20) << report;
  // What the delivery missed: the cells no two images recalled, split by which way they face,
  // with a point per missed cell for the plots.
  const double missed = number_after(report, "share");
  EXPECT_NEAR(missed, 1.0 - number_after(report, "completeness"), 1e-4) << report;
  EXPECT_NEAR(number_after(report, "facing_up") + number_after(report, "facing_side") + number_after(report, "facing_down"), missed, 1e-4)
      << report;
  EXPECT_GE(number_after(report, "seen_once"), 0.0) << report;
  EXPECT_LE(number_after(report, "seen_once"), missed + 1e-6) << "seen once is a part of what was missed: " << report;
  {
    std::istringstream points(read(out / "plots/missed_points.csv"));
    std::size_t rows = 0;
    for (std::string line; std::getline(points, line);) ++rows;
    if (missed > 0) {
      EXPECT_GT(rows, 0U) << "a missed cell is drawn";
    }
    EXPECT_LE(double(rows), missed * number_after(report, "surface_cells") + 0.5) << "at most one point per missed cell";
  }
  EXPECT_NE(report.find("\"delivery_problems\": []"), std::string::npos) << report;
  EXPECT_GE(number_after(report, "prediction_change_median_m"), 0.0) << report;
  EXPECT_EQ(report.find("\"prediction_change_median_m\": null"), std::string::npos) << "successive predictions were compared: " << report;
  // The delivery folder, complete: the images and their COLMAP model, the target cloud, the
  // map, the log, the report with its plots.
  for (const char* file : {"first_frame.png", "timeline.csv", "routes.csv", "mission.log", "map.bt", "map_target.bt", "report.json", "report.md",
                           "cameras.txt", "images.txt", "points3D.txt", "target.ply", "prediction.ply", "images/000001.jpg", "plots/trajectory_top.png",
                           "plots/trajectory_side.png", "plots/completeness.png", "plots/speed.png", "plots/latency.png"})
    EXPECT_GT(fs::exists(out / file) ? fs::file_size(out / file) : 0U, 100U) << file;
  const std::string images = read(out / "images.txt");
  std::size_t entries = 0;
  for (std::size_t at = images.find(".jpg\n"); at != std::string::npos; at = images.find(".jpg\n", at + 1)) ++entries;
  EXPECT_EQ(double(entries), number_after(report, "images")) << "one model entry per delivered image";
  EXPECT_NE(read(out / "report.md").find("![completeness](plots/completeness.png)"), std::string::npos);
  // routes.csv: each planning cycle's targets on the predicted surface, the open ones among them.
  std::istringstream routes(read(out / "routes.csv"));
  std::string header, row;
  std::getline(routes, header);
  EXPECT_NE(header.find(",lead,surface_targets,open_targets,coverable_targets,missed_targets,written_off_cells,legs_over_mesh,"
                        "legs_through_mesh,unreachable_viewpoints"),
            std::string::npos)
      << header;
  std::size_t cycles = 0;
  while (std::getline(routes, row)) {
    std::vector<double> column;
    std::istringstream fields(row);
    for (std::string f; std::getline(fields, f, ',');) column.push_back(f.empty() ? -1.0 : std::atof(f.c_str()));
    ASSERT_EQ(column.size(), 22U) << row;
    EXPECT_GT(column[14], 0) << row;
    EXPECT_LE(column[15], column[14]) << row;
    EXPECT_LE(column[16], column[15]) << row;
    EXPECT_GE(column[17], 0) << row;
    EXPECT_GE(column[18], 0) << row;
    EXPECT_GE(column[21], 0) << row;
    ++cycles;
  }
  EXPECT_GT(cycles, 10U);
  fs::remove_all(out);
  fs::remove(log);
}

TEST(FlycoSimMission, ATargetThatIsNeverFoundEndsInAReturnAndALanding) {
  // The user's box on empty sky: the prompt is valid, the drone takes off, perception never
  // finds a target in it, and after the mission's 60 s the failsafe brings it back and lands it
  // with a clear reason (the camera, which delivers frames throughout, is not blamed).
  const fs::path out = fs::temp_directory_path() / ("flyco-sim-never-found-" + std::to_string(::getpid()));
  const fs::path log = out.string() + ".log";
  const std::string scene = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/small/scene.toml";
  const int status = std::system((std::string(FLYCO_SIM_BINARY) + " --scene " + scene + " --box 470,10,630,120 --max-time 300 --out " +
                                  out.string() + " > " + log.string() + " 2>&1")
                                     .c_str());
  const std::string output = read(log);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find("landed (target never found)"), std::string::npos) << output;
  const std::string report = read(out / "report.json");
  EXPECT_NE(report.find("\"outcome\": \"target never found\""), std::string::npos) << report;
  EXPECT_EQ(number_after(report, "images"), 0) << report;
  EXPECT_LT(number_after(report, "flight_time_s"), 120) << report;
  fs::remove_all(out);
  fs::remove(log);
}

TEST(FlycoSimMission, ASeedFliesTheSameMissionEveryTimeWhateverTheLoad) {
  // Lockstep charges compute a fixed simulated time, the ground's prediction a modelled one and
  // the route's searches end on their kick bounds: two runs of one seed, side by side (each
  // loading the host for the other), fly, map and plan the same. Without that a benchmark's
  // difference between two builds could be the host's load.
  const std::string scene = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/small/scene.toml";
  std::vector<fs::path> outs;
  for (const char* name : {"a", "b"})
    outs.push_back(fs::temp_directory_path() / ("flyco-sim-repeat-" + std::string(name) + "-" + std::to_string(::getpid())));
  {
    std::vector<std::unique_ptr<flyco::test::Child>> runs;
    for (const fs::path& out : outs)
      runs.push_back(std::make_unique<flyco::test::Child>(
          FLYCO_SIM_BINARY, std::vector<std::string>{"--scene", scene, "--seed", "3", "--max-scan", "30", "--max-time", "120", "--out", out.string()},
          out.string() + ".log"));
    for (auto& run : runs) {
      ASSERT_TRUE(run->spawned());
      EXPECT_EQ(run->wait(std::chrono::minutes(10)), 0);
    }
  }
  for (const char* file : {"timeline.csv", "routes.csv", "target.ply", "images.txt"}) {
    const std::string a = read(outs[0] / file), b = read(outs[1] / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs between two runs of one seed";
  }
  for (const fs::path& out : outs) {
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}

}  // namespace
