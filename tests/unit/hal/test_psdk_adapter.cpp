// SPDX-License-Identifier: Apache-2.0
// The PSDK flight-controller adapter against the fake PSDK: call sequence, authority, modes,
// frame conversions, the command watchdog and authority lost in flight.
#include <gtest/gtest.h>

#include <cmath>

#include "fake_psdk_state.hpp"
#include "flyco/hal/dji_psdk/psdk_flight_controller.hpp"
#include "flyco/platform/sim_clock.hpp"

namespace flyco::hal::dji_psdk {
namespace {

using namespace std::chrono_literals;
namespace fake = flyco::fake_psdk;

class PsdkAdapter : public ::testing::Test {
 protected:
  PsdkAdapter() { fake::reset(); }
  platform::SimClock clock_;
  PsdkFlightController fc_{clock_};
};

TEST_F(PsdkAdapter, InitSubscribesWithinTheSdkLimits) {
  ASSERT_TRUE(fc_.init());
  EXPECT_EQ(fake::state().subscribed.size(), 6U);  // the fake refuses > 4 rates or > 242 B/rate
  EXPECT_EQ(fake::state().calls.front(), "FlightController_Init");
}

TEST_F(PsdkAdapter, AuthorityRefusedOutsidePMode) {
  ASSERT_TRUE(fc_.init());
  fake::state().rc_in_p_mode = false;
  const platform::Status s = fc_.request_authority();
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("P-mode"), std::string::npos) << s.message();
  EXPECT_FALSE(fc_.take_off());
  EXPECT_FALSE(fc_.command_velocity({{1, 0, 0}, 0}));
  fc_.service();
  EXPECT_TRUE(fake::state().actions.empty());
}

TEST_F(PsdkAdapter, CallSequenceModesAndFrameConversion) {
  ASSERT_TRUE(fc_.init());
  ASSERT_TRUE(fc_.request_authority());
  const auto& m = fake::state().mode;
  EXPECT_EQ(m.horizontalControlMode, DJI_FLIGHT_CONTROLLER_HORIZONTAL_VELOCITY_CONTROL_MODE);
  EXPECT_EQ(m.verticalControlMode, DJI_FLIGHT_CONTROLLER_VERTICAL_VELOCITY_CONTROL_MODE);
  EXPECT_EQ(m.yawControlMode, DJI_FLIGHT_CONTROLLER_YAW_ANGLE_RATE_CONTROL_MODE);
  EXPECT_EQ(m.horizontalCoordinate, DJI_FLIGHT_CONTROLLER_HORIZONTAL_GROUND_COORDINATE);
  EXPECT_EQ(m.stableControlMode, DJI_FLIGHT_CONTROLLER_STABLE_CONTROL_MODE_ENABLE);
  ASSERT_TRUE(fc_.take_off());
  // 1 m/s east, 2 m/s north, 0.5 m/s up, turning left at 0.1 rad/s.
  ASSERT_TRUE(fc_.command_velocity({{1.0, 2.0, 0.5}, 0.1}));
  fc_.service();
  ASSERT_EQ(fake::state().actions.size(), 1U);
  const auto& a = fake::state().actions.back();
  EXPECT_FLOAT_EQ(a.x, 2.0F);  // north
  EXPECT_FLOAT_EQ(a.y, 1.0F);  // east
  EXPECT_FLOAT_EQ(a.z, 0.5F);
  EXPECT_NEAR(a.yaw, -0.1 * 180 / M_PI, 1e-4);  // clockwise-positive deg/s
  const std::vector<std::string> expected = {"FlightController_Init", "FcSubscription_Init",
                                             "ObtainJoystickCtrlAuthority", "SetJoystickMode", "StartTakeoff"};
  EXPECT_EQ(fake::state().calls, expected);
  fc_.deinit();
  EXPECT_FALSE(fake::state().authority) << "deinit releases authority";
}

TEST_F(PsdkAdapter, NonFiniteAndOverspeedCommands) {
  ASSERT_TRUE(fc_.init());
  ASSERT_TRUE(fc_.request_authority());
  EXPECT_FALSE(fc_.command_velocity({{std::nan(""), 0, 0}, 0}));
  EXPECT_FALSE(fc_.command_velocity({{0, 0, 0}, INFINITY}));
  ASSERT_TRUE(fc_.command_velocity({{30, 40, 9}, 10}));
  fc_.service();
  const auto& a = fake::state().actions.back();
  EXPECT_NEAR(std::hypot(a.x, a.y), 5.0, 1e-4);  // clamped to the configured 5 m/s
  EXPECT_FLOAT_EQ(a.z, 2.0F);
  EXPECT_NEAR(a.yaw, -60.0, 1e-3);
}

TEST_F(PsdkAdapter, WatchdogSendsZeroWhenCommandsStop) {
  ASSERT_TRUE(fc_.init());
  ASSERT_TRUE(fc_.request_authority());
  ASSERT_TRUE(fc_.command_velocity({{1, 0, 0}, 0}));
  fc_.service();
  EXPECT_FLOAT_EQ(fake::state().actions.back().y, 1.0F);
  clock_.advance_to(600ms);
  fc_.service();
  const auto& a = fake::state().actions.back();
  EXPECT_EQ(a.x, 0.0F);
  EXPECT_EQ(a.y, 0.0F);
  EXPECT_EQ(a.z, 0.0F);
  EXPECT_EQ(fc_.counters().watchdog_brakes, 1U);
}

TEST_F(PsdkAdapter, AuthorityLostInFlightStopsCommanding) {
  ASSERT_TRUE(fc_.init());
  ASSERT_TRUE(fc_.request_authority());
  ASSERT_TRUE(fc_.command_velocity({{1, 0, 0}, 0}));
  fake::state().authority = false;  // e.g. the pilot flipped the RC mode switch
  fc_.service();
  EXPECT_EQ(fc_.counters().command_errors, 1U);
  EXPECT_FALSE(fc_.telemetry().have_authority);
  fc_.service();
  EXPECT_FALSE(fc_.command_velocity({{1, 0, 0}, 0}));
}

TEST_F(PsdkAdapter, TelemetryInFlycoFrames) {
  ASSERT_TRUE(fc_.init());
  auto& s = fake::state();
  // Nose east: in NED that is heading 90 deg, q = (cos 45, 0, 0, sin 45); in ENU/FLU, yaw 0.
  s.quaternion = {float(std::sqrt(0.5)), 0, 0, float(std::sqrt(0.5))};
  s.velocity.data = {1.0F, 0.0F, 0.5F};  // 1 m/s north, 0.5 m/s up
  s.position = {0.1, 0.9, 100.0F, 12};
  s.altitude = 100.0F;
  s.battery = {5000, 48000, -20000, 87};
  s.flight_status = 2;
  fc_.service();
  s.position.latitude += 1e-5;  // about 63.8 m north
  s.altitude = 105.0F;
  fc_.service();
  const FcTelemetry t = fc_.telemetry();
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.attitude.w, 1.0, 1e-6);
  EXPECT_NEAR(t.attitude.z, 0.0, 1e-6);
  EXPECT_NEAR(t.velocity.x, 0.0, 1e-6);
  EXPECT_NEAR(t.velocity.y, 1.0, 1e-6);
  EXPECT_NEAR(t.velocity.z, 0.5, 1e-6);
  EXPECT_NEAR(t.position.y, 63.78, 0.05);
  EXPECT_NEAR(t.position.x, 0.0, 1e-6);
  EXPECT_NEAR(t.position.z, 5.0, 1e-4);
  EXPECT_NEAR(t.battery_fraction, 0.87, 1e-9);
  EXPECT_EQ(t.state, FlightState::kInAir);
}

}  // namespace
}  // namespace flyco::hal::dji_psdk
