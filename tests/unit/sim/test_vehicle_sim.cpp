// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "flyco/hal/sim/vehicle_sim.hpp"
#include "sim_test_scenes.hpp"

namespace flyco::hal::sim {
namespace {

using test::box;

void run(VehicleSim& v, double seconds, const World* w = nullptr) {
  for (int i = 0; i < int(seconds * 500); ++i) v.step(0.002, w);
}

TEST(VehicleSim, TakesOffTracksVelocityAndLands) {
  VehicleSim v({}, {0, 0, 0}, 0);
  run(v, 1.0);
  EXPECT_EQ(v.state().flight, FlightState::kOnGround) << "does nothing until asked";
  ASSERT_TRUE(v.take_off());
  run(v, 3.0);
  EXPECT_EQ(v.state().flight, FlightState::kInAir);
  EXPECT_NEAR(v.state().position.z, 1.5, 0.4);
  v.command({{1.0, 0, 0}, 0.2});
  run(v, 3.0);
  EXPECT_NEAR(v.state().velocity.x, 1.0, 0.05) << "first-order tracking settles within 3 s";
  EXPECT_NEAR(v.state().yaw, 0.6, 0.02);
  v.command({{0, 0, 0}, 0});
  ASSERT_TRUE(v.land());
  run(v, 5.0);
  EXPECT_EQ(v.state().flight, FlightState::kOnGround);
  EXPECT_DOUBLE_EQ(v.state().position.z, 0.0);
}

TEST(VehicleSim, AccelerationIsLimited) {
  VehicleSim v({.max_acceleration = 2.0}, {0, 0, 0}, 0);
  v.take_off();
  run(v, 3.0);
  v.command({{5.0, 0, 0}, 0});
  const double before = v.state().velocity.x;
  run(v, 0.5);
  EXPECT_LE(v.state().velocity.x - before, 2.0 * 0.5 + 1e-6);
}

TEST(VehicleSim, BatteryDrainsOverTheEndurance) {
  VehicleSim v({.endurance_s = 100.0}, {0, 0, 0}, 0);
  v.take_off();
  run(v, 50.0);
  EXPECT_NEAR(v.state().battery, 0.5, 0.01);
}

TEST(VehicleSim, FlyingIntoAWallIsACollision) {
  World w;
  w.add_ground(100);
  const auto wall = w.add_mesh("wall", ObjectRole::kClutter, box(5, -10, 0, 6, 10, 10));
  ASSERT_TRUE(w.commit());
  VehicleSim v({}, {0, 0, 0}, 0);
  v.take_off();
  run(v, 3.0, &w);
  EXPECT_FALSE(v.state().collided) << "standing on and lifting off the ground is no crash";
  v.command({{2.0, 0, 0}, 0});
  run(v, 5.0, &w);
  EXPECT_TRUE(v.state().collided);
  EXPECT_EQ(v.state().collided_with, wall);
  EXPECT_LT(v.state().position.x, 5.0 - 0.5);
}

TEST(VehicleSim, GustsPushButSameSeedSameFlight) {
  auto fly = [] {
    VehicleSim v({.gust_sigma = 1.0, .seed = 7}, {0, 0, 0}, 0);
    v.take_off();
    run(v, 10.0);
    return v.state().position;
  };
  const Vec3 a = fly(), b = fly();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_GT(std::abs(a.x) + std::abs(a.y), 0.01) << "the wind moved it";
}

}  // namespace
}  // namespace flyco::hal::sim
