// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/hal/sim/lidar_sim.hpp"
#include "sim_test_scenes.hpp"

namespace flyco::hal::sim {
namespace {

using namespace std::chrono_literals;
using test::box;

TEST(LidarSim, RateFieldOfViewAndRanges) {
  World w;
  w.add_ground(100);
  w.add_mesh("wall", ObjectRole::kTarget, box(8, -50, 0, 9, 50, 30));
  ASSERT_TRUE(w.commit());
  LidarSim lidar({.range_noise_sigma = 0.0});
  SensorPose pose;
  pose.position = {0, 0, 1.5};
  std::size_t packets = 0, points = 0, returns = 0, wall_hits = 0;
  double el_min = 90, el_max = -90;
  for (int step = 0; step < 100; ++step) {  // 1 s in 10 ms steps
    lidar.scan(w, pose, pose, platform::Nanos{10ms * step}, platform::Nanos{10ms * (step + 1)},
               [&](std::span<const LidarPoint> pts, std::uint64_t, std::uint64_t span) {
                 ++packets;
                 EXPECT_EQ(pts.size(), 96U);
                 EXPECT_NEAR(double(span), 95 * 5000.0, 1.0);  // 5 us between points
                 for (const auto& p : pts) {
                   ++points;
                   const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
                   if (r == 0) continue;
                   ++returns;
                   EXPECT_LE(r, 40.0 + 1e-3);
                   const double el = std::asin(p.z / r) * 180 / M_PI;
                   el_min = std::min(el_min, el);
                   el_max = std::max(el_max, el);
                   if (p.x > 7.9 && p.x < 8.1) ++wall_hits;
                 }
               });
  }
  EXPECT_NEAR(double(points), 200'000, 100);
  EXPECT_EQ(packets, points / 96);
  EXPECT_GE(el_min, -7.0 - 1e-6);
  EXPECT_LE(el_max, 52.0 + 1e-6);
  EXPECT_LT(el_min, -6.0);
  EXPECT_GT(el_max, 45.0);  // the wall and the ground return across the whole field
  EXPECT_GT(wall_hits, 10'000U);
  EXPECT_LT(returns, points) << "rays into the sky give zero points";
}

TEST(LidarSim, SameSeedSamePoints) {
  World w;
  w.add_ground(100);
  ASSERT_TRUE(w.commit());
  auto run = [&] {
    LidarSim lidar({.seed = 42});
    SensorPose pose;
    pose.position = {0, 0, 2};
    std::vector<float> xs;
    lidar.scan(w, pose, pose, 0ns, 20ms, [&](std::span<const LidarPoint> pts, std::uint64_t, std::uint64_t) {
      for (const auto& p : pts) xs.push_back(p.x);
    });
    return xs;
  };
  EXPECT_EQ(run(), run());
}

TEST(CameraSim, RendersColourIdsAndDepth) {
  World w;
  w.add_ground(100);
  const auto target = w.add_mesh("t", ObjectRole::kTarget, box(10, -3, 0, 12, 3, 6));
  ASSERT_TRUE(w.commit());
  CameraSim cam({.width = 160, .height = 90, .horizontal_fov_deg = 90});
  // Looking along +x from 2 m height: optical z = world x, optical x = -world y, y = -world z.
  SensorPose pose;
  pose.position = {0, 0, 2};
  pose.rotation = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  RenderedImage img;
  cam.render(w, pose, {.colour = true, .object_ids = true, .depth = true}, img);
  ASSERT_EQ(img.bgr.size(), 160U * 90U * 3U);
  const std::size_t centre = 45 * 160 + 80;
  EXPECT_EQ(img.object_id[centre], target);
  EXPECT_NEAR(img.depth[centre], 10.0, 0.05);
  EXPECT_GT(img.bgr[3 * centre + 2], img.bgr[3 * centre + 1]) << "the target is red";
  EXPECT_EQ(img.object_id[0], 0U) << "top-left corner is sky";
  EXPECT_EQ(img.object_id[89 * 160 + 5], 1U) << "bottom-left is ground";
  EXPECT_NEAR(img.intrinsics.fx, 80.0, 1e-9);
}

}  // namespace
}  // namespace flyco::hal::sim
