// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "flyco/hal/sim/scene.hpp"
#include "flyco/hal/sim/simulator.hpp"
#include "flyco/platform/sim_clock.hpp"

namespace flyco::hal::sim {
namespace {

const std::string kDefaultScene = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default/scene.toml";

TEST(Scene, DefaultSceneLoadsAndBuilds) {
  Scene scene;
  const platform::Status s = load_scene(kDefaultScene, scene);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(scene.name, "fire-station");
  EXPECT_EQ(scene.objects.size(), 4U);
  EXPECT_EQ(scene.prompt.text, "scan the red-brick building");
  ASSERT_TRUE(scene.prompt.box);
  EXPECT_EQ(scene.lidar_mount, LidarMount::kInverted) << "[lidar] mount = \"inverted\"";
  World world;
  std::uint32_t target = 0;
  ASSERT_TRUE(build_world(scene, world, target));
  EXPECT_EQ(world.object(target)->name, "fire_station");
  EXPECT_EQ(world.object(target)->mesh.colours.front(), (Rgb{150, 62, 45}));
}

// The prompt box must frame the target in the first camera frame, as a user's box would: in
// the default scene and in every benchmark scene (whose meshes come from ../shared/data).
class BundledScene : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledScene, LoadsAndItsPromptBoxFramesTheTargetOnTheFirstFrame) {
  Scene scene;
  const std::string path = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/" + GetParam() + "/scene.toml";
  const platform::Status loaded = load_scene(path, scene);
  ASSERT_TRUE(loaded) << loaded.message();
  ASSERT_TRUE(scene.prompt.box);
  World world;
  std::uint32_t target = 0;
  ASSERT_TRUE(build_world(scene, world, target));
  platform::SimClock clock;
  SimulatorConfig config;
  config.camera = scene.camera;
  config.start = scene.takeoff_position;
  config.start_yaw = scene.takeoff_yaw;
  Simulator sim(world, config, clock);
  RenderedImage img;
  sim.render({.colour = false, .object_ids = true}, img);
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  for (int v = 0; v < scene.camera.height; ++v)
    for (int u = 0; u < scene.camera.width; ++u)
      if (img.object_id[std::size_t(v) * scene.camera.width + u] == target) {
        x0 = std::min(x0, u);
        y0 = std::min(y0, v);
        x1 = std::max(x1, u);
        y1 = std::max(y1, v);
      }
  ASSERT_GE(x1, 0) << "target not visible";
  const auto& b = *scene.prompt.box;
  const double inter = std::max(0, std::min(x1, b[2]) - std::max(x0, b[0])) *
                       double(std::max(0, std::min(y1, b[3]) - std::max(y0, b[1])));
  const double uni = double(x1 - x0) * (y1 - y0) + double(b[2] - b[0]) * (b[3] - b[1]) - inter;
  EXPECT_GT(inter / uni, 0.7) << "target's box in the first frame: [" << x0 << ", " << y0 << ", " << x1 << ", " << y1 << "]";
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledScene, ::testing::Values("default", "small", "house-row", "water-tower"));

TEST(Scene, BadScenesAreRefusedWithFileLineAndKey) {
  const std::string dir = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default/";
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"[scene]\nname = \"x\"\n[[object]]\nname = \"a\"\nmesh = \"fire_station.obj\"\nrole = \"target\"\nspeed = 3\n"
       "[prompt]\ntext = \"t\"\nbox = [1, 1, 5, 5]\n",
       ":7:9: object[0].speed: unknown key"},
      {"[scene]\nname = \"x\"\n[[object]]\nname = \"a\"\nmesh = \"nope.obj\"\nrole = \"target\"\n[prompt]\ntext = \"t\"\n"
       "box = [1, 1, 5, 5]\n",
       "object[0].mesh: no such file"},
      {"[scene]\nname = \"x\"\n[[object]]\nname = \"a\"\nmesh = \"fire_station.obj\"\nrole = \"target\"\nouter_mesh = \"nope.obj\"\n"
       "[prompt]\ntext = \"t\"\nbox = [1, 1, 5, 5]\n",
       "object[0].outer_mesh: no such file"},
      {"[scene]\nname = \"x\"\n[[object]]\nname = \"a\"\nmesh = \"fire_station.obj\"\nrole = \"clutter\"\n[prompt]\n"
       "text = \"t\"\nbox = [1, 1, 5, 5]\n",
       "exactly one object must have role = \"target\""},
      {"[scene]\nname = \"x\"\n[[object]]\nname = \"a\"\nmesh = \"fire_station.obj\"\nrole = \"target\"\n"
       "position = [1, 2]\n[prompt]\ntext = \"t\"\nbox = [1, 1, 5, 5]\n",
       ":7:12: object[0].position: expected an array of 3 numbers"},
      {"[scene]\nname = \"x\"\n[[object]]\nname = \"a\"\nmesh = \"fire_station.obj\"\nrole = \"target\"\n[prompt]\n"
       "text = \"t\"\nbox = [100, 1, 5, 5]\n",
       "prompt.box: box must satisfy"},
      {"[scene]\nname = \"x\"\n[lidar]\nrange_max = -4\n", "lidar.range_max: value"},
      {"[scene]\nname = \"x\"\n[lidar]\nmount = \"sideways\"\n", "lidar.mount: expected \"upright\" or \"inverted\", got \"sideways\""},
      {"[scene\nname = 1\n", ":1:"},
  };
  for (const auto& c : cases) {
    const std::string path = dir + "test-scene-" + std::to_string(::getpid()) + ".toml";
    {
      std::ofstream f(path);
      f << c.text;
    }
    Scene scene;
    const platform::Status s = load_scene(path, scene);
    std::remove(path.c_str());
    ASSERT_FALSE(s) << c.text;
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << "wanted '" << c.expected << "' in:\n" << s.message();
  }
}

}  // namespace
}  // namespace flyco::hal::sim
