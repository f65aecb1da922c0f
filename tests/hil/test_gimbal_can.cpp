// SPDX-License-Identifier: Apache-2.0
// The real R SDK gimbal driver controlling the simulated gimbal through R SDK frames over the
// CAN test transport, each on its own thread as on the drone.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "flyco/hal/dji_rsdk/rsdk_gimbal.hpp"
#include "flyco/hal/sim/rsdk_gimbal_sim.hpp"
#include "flyco/hal/socketcan/linux_can_bus.hpp"

namespace flyco {
namespace {

using namespace std::chrono_literals;
constexpr double kDeg = M_PI / 180.0;

struct GimbalRig {
  explicit GimbalRig(hal::sim::SimGimbalConfig sim_config = {},
                     hal::dji_rsdk::RsdkGimbalConfig driver_config = {})
      : buses(hal::socketcan::SocketpairCanBus::make_pair()),
        driver(clock, *buses.first, driver_config),
        gimbal(*buses.second, sim_config) {
    device = std::thread([this] {
      while (!stop) {
        gimbal.step(clock.now());
        std::this_thread::sleep_for(2ms);
      }
    });
    driver_thread = std::thread([this] {
      while (!stop) {
        if (!driver.service(10ms)) std::this_thread::sleep_for(10ms);
      }
    });
  }
  ~GimbalRig() {
    stop = true;
    device.join();
    driver_thread.join();
  }

  platform::MonotonicClock clock;
  std::pair<std::unique_ptr<hal::socketcan::SocketpairCanBus>, std::unique_ptr<hal::socketcan::SocketpairCanBus>> buses;
  hal::dji_rsdk::RsdkGimbal driver;
  hal::sim::SimRsdkGimbal gimbal;
  std::atomic<bool> stop{false};
  std::thread device, driver_thread;
};

TEST(GimbalOverCan, AngleCommandIsReachedAndReportedBack) {
  GimbalRig rig;
  ASSERT_TRUE(rig.driver.command_angles(-30 * kDeg, 20 * kDeg, 500ms));
  std::this_thread::sleep_for(2000ms);
  const auto s = rig.gimbal.state();
  EXPECT_NEAR(s.pitch_deg, -30.0, 0.2);
  EXPECT_NEAR(s.yaw_deg, 20.0, 0.2);
  const hal::GimbalAttitude a = rig.driver.attitude();
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.pitch / kDeg, -30.0, 0.3);
  EXPECT_NEAR(a.yaw / kDeg, 20.0, 0.3);
  const hal::GimbalCounters c = rig.driver.counters();
  EXPECT_GT(c.replies, 5U);
  EXPECT_EQ(c.errors, 0U);
}

hal::dji_rsdk::RsdkGimbalConfig fast_driver() {
  hal::dji_rsdk::RsdkGimbalConfig c;
  c.limits.max_rate = 90 * kDeg;
  return c;
}

TEST(GimbalOverCan, PitchCommandsAreClampedToTheLimits) {
  GimbalRig rig({}, fast_driver());
  ASSERT_TRUE(rig.driver.command_angles(-170 * kDeg, 0, 200ms));  // clamped to -100 deg
  std::this_thread::sleep_for(1800ms);
  EXPECT_NEAR(rig.gimbal.state().pitch_deg, -100.0, 0.2);
  EXPECT_FALSE(rig.driver.command_angles(std::nan(""), 0, 100ms));
  EXPECT_FALSE(rig.driver.command_rates(0, INFINITY));
}

// One rate command and then silence from the caller: the driver's keep-alive keeps the gimbal
// moving past the gimbal's own 0.5 s expiry, until the command's 1 s lifetime ends.
TEST(GimbalOverCan, RateKeepAliveOutlastsTheGimbalsExpiryThenStops) {
  GimbalRig rig;
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(rig.driver.command_rates(10 * kDeg, 0));
  std::this_thread::sleep_for(2500ms);
  const auto s = rig.gimbal.state();
  EXPECT_NEAR(s.pitch_deg, 10.0, 1.5) << "moved for the 1 s lifetime at 10 deg/s";
  EXPECT_GT(s.speed_commands, 8U) << "resent at 10 Hz, then a stop";
  EXPECT_EQ(s.pitch_rate_dps, 0.0);
}

TEST(GimbalOverCan, WorksWithLegacyRepliesInEitherAngleOrder) {
  for (auto order : {hal::dji_rsdk::LegacyAngleOrder::kYawRollPitch, hal::dji_rsdk::LegacyAngleOrder::kYawPitchRoll}) {
    hal::sim::SimGimbalConfig sim;
    sim.layout = hal::dji_rsdk::ReplyLayout::kLegacy;
    sim.legacy_order = order;
    hal::dji_rsdk::RsdkGimbalConfig drv = fast_driver();
    drv.legacy_angle_order = order;
    GimbalRig rig(sim, drv);
    ASSERT_TRUE(rig.driver.command_angles(-45 * kDeg, -10 * kDeg, 300ms));
    std::this_thread::sleep_for(1500ms);
    const hal::GimbalAttitude a = rig.driver.attitude();
    ASSERT_TRUE(a.valid);
    EXPECT_NEAR(a.pitch / kDeg, -45.0, 0.3);
    EXPECT_NEAR(a.yaw / kDeg, -10.0, 0.3);
  }
}

// Whether `done()` came true within `limit` of wall time, looked at every 50 ms (a loaded
// machine can hold the rig's threads back well past the time the driver itself needs).
template <typename Done>
bool within(std::chrono::milliseconds limit, Done&& done) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(50ms);
  }
  return true;
}

TEST(GimbalOverCan, SilentGimbalCountsTimeouts) {
  GimbalRig rig;
  rig.gimbal.set_silent(true);
  // An attitude query every 100 ms, each given 100 ms: two timeouts come within about 400 ms
  // unloaded. At a fixed 700 ms the test once failed while three flights shared the two cores.
  EXPECT_TRUE(within(5000ms, [&] { return rig.driver.counters().timeouts >= 2U; })) << rig.driver.counters().timeouts << " timeouts";
  EXPECT_FALSE(rig.driver.attitude().valid);
}

TEST(GimbalOverCan, BusOffMakesTheGimbalUnavailableWithoutCrashing) {
  GimbalRig rig;
  ASSERT_TRUE(rig.driver.command_angles(-10 * kDeg, 0, 200ms));
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(rig.buses.second->inject_error(hal::CanErrorState::kBusOff));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(rig.buses.first->error_state(), hal::CanErrorState::kBusOff);
  const platform::Status s = rig.driver.command_angles(-20 * kDeg, 0, 200ms);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("bus off"), std::string::npos);
  // Recovery: the controller restarts and commands work again.
  ASSERT_TRUE(rig.buses.second->inject_error(hal::CanErrorState::kActive));
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(rig.driver.command_angles(-20 * kDeg, 0, 200ms));
}

}  // namespace
}  // namespace flyco
