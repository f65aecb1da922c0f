// SPDX-License-Identifier: Apache-2.0
// Scenario (issue "The closed loop", item 7): the real flyco-sim binary flies one short mission
// end to end on the small scene (a shed, a pine, one seed): prompt, take-off, the closed loop,
// return, landing; it must land without contact, have covered most of the shed, and write the
// delivery folder complete. The scan is cut at 150 s (the mission's scan time limit, the same
// path as its own 900 s default) so that the run stays within a few minutes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  const fs::path out = fs::temp_directory_path() / ("flyco-sim-mission-" + std::to_string(::getpid()));
  const fs::path log = out.string() + ".log";
  const std::string scene = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/small/scene.toml";
  const int status = std::system((std::string(FLYCO_SIM_BINARY) + " --scene " + scene + " --max-scan 150 --max-time 400 --out " + out.string() +
                                  " > " + log.string() + " 2>&1")
                                     .c_str());
  const std::string output = read(log);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  const std::string report = read(out / "report.json");
  std::printf("%s\n", report.substr(0, report.find("\"events\"")).c_str());
  EXPECT_NE(report.find("\"result\": \"landed\""), std::string::npos) << report;
  EXPECT_EQ(report.find("\"collided_with\": \"shed\""), std::string::npos) << report;
  EXPECT_GE(number_after(report, "closest_approach_m"), 0.55) << report;
  EXPECT_GT(number_after(report, "coverage_true"), 0.5) << "the scan covered the shed: " << report;
  for (const char* file : {"first_frame.png", "coverage.csv", "mission.log", "map.bt", "map_target.bt", "report.json"})
    EXPECT_GT(fs::exists(out / file) ? fs::file_size(out / file) : 0U, 100U) << file;
  fs::remove_all(out);
  fs::remove(log);
}

}  // namespace
