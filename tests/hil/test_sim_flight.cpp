// SPDX-License-Identifier: Apache-2.0
// HIL: the onboard drivers fly the simulated aircraft in lockstep: take off, fly a 6 m square
// through the FlightController with the gimbal following commands over CAN, land, shut down
// cleanly. Then the scripted faults.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "hil_scene.hpp"
#include "lockstep_stack.hpp"
#include "square_mission.hpp"

namespace flyco::test {
namespace {

using namespace std::chrono_literals;

TEST(SimFlight, TakeOffFlySquareAndLand) {
  hal::sim::World world;
  ASSERT_TRUE(sim_app::build_test_world(world, kSceneDir));
  sim_app::LockstepStack rig(world);
  SquareMission mission;
  const std::optional<platform::Nanos> flown = fly_square(rig, mission, [](platform::Nanos) {});
  ASSERT_TRUE(flown.has_value());
  const platform::Nanos end = *flown;
  const auto& v = rig.sim().vehicle();
  EXPECT_FALSE(v.collided);
  EXPECT_EQ(v.flight, hal::FlightState::kOnGround);
  ASSERT_EQ(mission.corner_errors.size(), 5U) << mission.failure;
  EXPECT_NEAR(v.position.x, 0, 0.3);
  EXPECT_NEAR(v.position.y, 0, 0.3);
  EXPECT_LT(end, 120s);
  // The gimbal followed the commands over CAN: 30 deg down at the end.
  EXPECT_NEAR(rig.sim().gimbal().pitch_deg, -30.0, 1.0);
  EXPECT_GT(rig.gimbal().counters().replies, 100U);
  // The LiDAR streamed the whole time: 2083 packets/s with no loss.
  const hal::LidarCounters c = rig.lidar().counters();
  const double seconds = double(end.count()) / 1e9;
  EXPECT_NEAR(double(c.packets), 2083.3 * seconds, 2083.3 * 0.02);
  EXPECT_EQ(c.lost, 0U);
  // Everything sent arrived, except what the last simulation step sent after the driver's last
  // run (at most 10 ms of data).
  EXPECT_LE(rig.sim().stats().lidar_packets - c.packets, 21U);
  EXPECT_EQ(rig.packets(), c.packets);
  EXPECT_NEAR(double(rig.imu_samples()), 200.0 * seconds, 5.0);
}

TEST(SimFlightFaults, AuthorityRefusedKeepsTheAircraftOnTheGround) {
  hal::sim::World world;
  ASSERT_TRUE(sim_app::build_test_world(world, kSceneDir));
  sim_app::LockstepStack rig(world);
  rig.sim().flight_controller().refuse_authority(true);
  SquareMission mission;
  mission.fc = &rig.fc();
  mission.gimbal = &rig.gimbal();
  ASSERT_TRUE(rig.start([&](platform::Nanos now) { mission.step(now); }));
  rig.run_until([&] { return mission.phase == SquareMission::Phase::kFailed; }, 5s);
  rig.stop();
  EXPECT_EQ(mission.phase, SquareMission::Phase::kFailed);
  EXPECT_NE(mission.failure.find("refused control authority"), std::string::npos) << mission.failure;
  EXPECT_EQ(rig.sim().vehicle().flight, hal::FlightState::kOnGround);
  EXPECT_FALSE(rig.fc().take_off()) << "no take-off without authority";
}

TEST(SimFlightFaults, LidarSilenceAndMalformedBurstAreSurvivedAndCounted) {
  hal::sim::World world;
  ASSERT_TRUE(sim_app::build_test_world(world, kSceneDir));
  sim_app::LockstepStack rig(world);
  ASSERT_TRUE(rig.start([](platform::Nanos) {}));
  rig.run_until([] { return false; }, 1s);
  const std::uint64_t before = rig.lidar().counters().packets;
  rig.sim().set_lidar_silent(true);
  rig.run_until([] { return false; }, 3s);
  const std::uint64_t during = rig.lidar().counters().packets;
  EXPECT_EQ(during, before) << "nothing arrives while the sensor is silent";
  rig.sim().set_lidar_silent(false);
  rig.sim().send_malformed_lidar_burst(500);
  rig.run_until([] { return false; }, 4s);
  rig.stop();
  const hal::LidarCounters c = rig.lidar().counters();
  EXPECT_EQ(c.malformed, 500U);
  EXPECT_NEAR(double(c.packets - during), 2083.3, 25.0) << "the stream resumed at full rate";
  // A silent sensor sends nothing, so its packet counter does not jump: no loss is counted.
  // The silence is a gap in time, which the stack's sensor timeout (mission issue) acts on.
  EXPECT_EQ(c.lost, 0U);
}

TEST(SimFlightFaults, CanBusOffLeavesTheGimbalUnavailableAndTheFlightUnaffected) {
  hal::sim::World world;
  ASSERT_TRUE(sim_app::build_test_world(world, kSceneDir));
  sim_app::LockstepStack rig(world);
  SquareMission mission;
  mission.fc = &rig.fc();
  mission.gimbal = &rig.gimbal();
  ASSERT_TRUE(rig.start([&](platform::Nanos now) { mission.step(now); }));
  rig.run_until([&] { return mission.phase == SquareMission::Phase::kLeg; }, 10s);
  ASSERT_TRUE(rig.sim().gimbal_side_can().inject_error(hal::CanErrorState::kBusOff));
  rig.run_until([&] { return mission.phase == SquareMission::Phase::kDone && rig.sim().vehicle().flight == hal::FlightState::kOnGround; },
                120s);
  rig.stop();
  EXPECT_EQ(rig.sim().vehicle().flight, hal::FlightState::kOnGround);
  EXPECT_FALSE(rig.sim().vehicle().collided);
  EXPECT_FALSE(rig.gimbal().command_angles(0, 0, std::chrono::milliseconds(100)));
}

}  // namespace
}  // namespace flyco::test

namespace flyco::test {
namespace {

// Same scene, same seed: the same flight, bit for bit, however the host schedules the threads.
TEST(SimFlight, SameSceneAndSeedFlyTheSameFlight) {
  auto fly = [] {
    hal::sim::World world;
    EXPECT_TRUE(sim_app::build_test_world(world, kSceneDir));
    hal::sim::SimulatorConfig config;
    config.vehicle.gust_sigma = 0.5;  // randomness that must repeat
    sim_app::LockstepStack rig(world, config);
    SquareMission mission;
    mission.fc = &rig.fc();
    mission.gimbal = &rig.gimbal();
    EXPECT_TRUE(rig.start([&](platform::Nanos now) { mission.step(now); }));
    rig.run_until([&] { return mission.leg >= 2; }, 60s);
    rig.stop();
    const auto v = rig.sim().vehicle();
    return std::make_tuple(v.position.x, v.position.y, v.position.z, rig.clock().now().count(),
                           rig.lidar().counters().packets, rig.sim().gimbal().pitch_deg);
  };
  const auto a = fly();
  const auto b = fly();
  EXPECT_EQ(std::get<0>(a), std::get<0>(b));
  EXPECT_EQ(std::get<1>(a), std::get<1>(b));
  EXPECT_EQ(std::get<2>(a), std::get<2>(b));
  EXPECT_EQ(std::get<3>(a), std::get<3>(b));
  EXPECT_EQ(std::get<4>(a), std::get<4>(b));
  EXPECT_EQ(std::get<5>(a), std::get<5>(b));
}

}  // namespace
}  // namespace flyco::test
