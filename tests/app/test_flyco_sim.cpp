// SPDX-License-Identifier: Apache-2.0
// Runs the real flyco-sim binary on the bundled scene: the systems-check flight lands, the
// delivery folder is written, and bad input is refused with the reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args, std::string& output) {
  const std::string log = (fs::temp_directory_path() / ("flyco-sim-log-" + std::to_string(::getpid()))).string();
  const int status = std::system((std::string(FLYCO_SIM_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  output = s.str();
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(FlycoSim, ChecksFlightOnTheDefaultSceneAndWritesTheDelivery) {
  const fs::path out = fs::temp_directory_path() / ("flyco-sim-out-" + std::to_string(::getpid()));
  std::string log;
  ASSERT_EQ(run("--hover 2 --out " + out.string(), log), 0) << log;
  EXPECT_NE(log.find("landed after"), std::string::npos) << log;
  EXPECT_NE(log.find("0 lost"), std::string::npos) << log;
  EXPECT_GT(fs::file_size(out / "first_frame.png"), 1000U);
  std::ifstream report(out / "report.json");
  std::stringstream r;
  r << report.rdbuf();
  EXPECT_NE(r.str().find("\"result\": \"landed\""), std::string::npos) << r.str();
  EXPECT_NE(r.str().find("\"lost\": 0"), std::string::npos) << r.str();
  fs::remove_all(out);
}

TEST(FlycoSim, RefusesBadInput) {
  std::string log;
  EXPECT_EQ(run("--scene /nonexistent/scene.toml", log), 2);
  EXPECT_NE(log.find("/nonexistent/scene.toml"), std::string::npos) << log;
  EXPECT_EQ(run("--hover -3", log), 2);
  EXPECT_NE(log.find("--hover"), std::string::npos) << log;
}

}  // namespace
