// SPDX-License-Identifier: Apache-2.0
// Runs the real flyco-sim binary on the bundled scene: the systems-check flight lands, the
// delivery folder is written, and bad input (options, a bad prompt) is refused with the reason
// before anything flies.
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

// The bundled scene with its prompt replaced, mesh paths made absolute so the copy can live
// in a temporary folder.
fs::path scene_with_prompt(const std::string& prompt_lines) {
  const fs::path dir = fs::path(FLYCO_SOURCE_DIR) / "hal/sim/scenes/default";
  std::ifstream in(dir / "scene.toml");
  std::stringstream out;
  std::string line;
  bool in_prompt = false;
  while (std::getline(in, line)) {
    if (line.rfind("[", 0) == 0) in_prompt = line == "[prompt]";
    if (in_prompt) {
      if (line == "[prompt]") out << line << "\n" << prompt_lines << "\n";
      continue;
    }
    if (const auto at = line.find("mesh = \""); at != std::string::npos) line.insert(at + 8, (dir / "").string());
    out << line << "\n";
  }
  const fs::path path = fs::temp_directory_path() / ("flyco-sim-scene-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << out.str();
  return path;
}

TEST(FlycoSim, ABadPromptIsRefusedOnTheGroundWithItsReason) {
  const fs::path out = fs::temp_directory_path() / ("flyco-sim-refused-" + std::to_string(::getpid()));
  std::string log;
  const fs::path empty = scene_with_prompt("text = \"  \"\nbox = [300, 6, 488, 186]");
  EXPECT_EQ(run("--scene " + empty.string() + " --out " + out.string(), log), 2) << log;
  EXPECT_NE(log.find("the text is empty"), std::string::npos) << log;
  EXPECT_NE(log.find("not taking off"), std::string::npos) << log;
  std::ifstream report(out / "report.json");
  std::stringstream r;
  r << report.rdbuf();
  EXPECT_NE(r.str().find("\"result\": \"prompt refused\""), std::string::npos) << r.str();
  const fs::path outside = scene_with_prompt("text = \"the station\"\nbox = [600, 6, 700, 186]");
  EXPECT_EQ(run("--scene " + outside.string() + " --out " + out.string(), log), 2) << log;
  EXPECT_NE(log.find("prompt.box"), std::string::npos) << "the scene file's own check names the key: " << log;
  fs::remove(empty);
  fs::remove(outside);
  fs::remove_all(out);
}

TEST(FlycoSim, RefusesBadInput) {
  // Each refused before anything flies, with the message naming what was wrong.
  const struct {
    const char* args;
    const char* names;
  } cases[] = {
      {"--scene /nonexistent/scene.toml", "/nonexistent/scene.toml"},
      {"--hover -3", "--hover"},
      {"--link-outage 30", "--link-outage"},
      {"--max-time abc", "--max-time"},
      // The research knobs: out of range or not a number.
      {"--min-opening 0.1", "--min-opening: expected metres"},
      {"--match-radius x", "--match-radius"},
      {"--matched-groups 9", "--matched-groups"},
      {"--min-new-targets 0", "--min-new-targets"},
      {"--coverage-threshold 1.5", "--coverage-threshold: expected a share"},
      {"--completion-window -1", "--completion-window: expected seconds in [0"},
      {"--recheck-support -1", "--recheck-support: expected metres"},
      {"--mark-support x", "--mark-support"},
      {"--mark-support -0.5", "--mark-support: expected metres in [0"},
      {"--support-cell -1", "--support-cell: expected metres in [0"},
      // A limit on a variant turned off, two radii for one recheck, a thinning of no support.
      {"--no-recheck-views --recheck-support 1", "which --no-recheck-views turns off"},
      {"--recheck-support 1 --mark-support 1", "give one of it and --recheck-support"},
      {"--mark-support 0 --support-cell 0.25", "which --mark-support 0 turns off"},
  };
  for (const auto& c : cases) {
    std::string log;
    EXPECT_EQ(run(c.args, log), 2) << c.args;
    EXPECT_NE(log.find(c.names), std::string::npos) << c.args << ": " << log;
  }
}

}  // namespace
