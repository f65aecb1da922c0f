// SPDX-License-Identifier: Apache-2.0
// Each failsafe of the mission (issue "The closed loop", item 1): link lost, battery, sensor
// timeouts, planner failure, geofence, target never found; and the config checks.
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/mission/mission_params.hpp"
#include "mission_harness.hpp"

namespace flyco::mission::test {
namespace {

TEST(MissionFailsafe, LinkDownScansOnWithTheOnboardPredictorThenHoldsAndComesBack) {
  MissionHarness h;
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.in.link_up = false;
  h.run_for(59s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "within link_carry_on_s the onboard predictor carries on";
  h.run_for(2s);
  ASSERT_EQ(h.sm.state(), MissionState::kHolding);
  EXPECT_EQ(h.sm.hold_reason(), Reason::kLinkLost);
  EXPECT_EQ(h.sm.action(), FlightAction::kHover);
  h.in.link_up = true;
  h.run_for(100ms);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  EXPECT_TRUE(h.saw(Reason::kLinkBack));
  EXPECT_EQ(h.sm.outcome(), Reason::kNone);
}

TEST(MissionFailsafe, LinkDownPastCarryOnAndHoldReturns) {
  MissionHarness h;
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.in.link_up = false;
  h.run_for(89s);
  EXPECT_EQ(h.sm.state(), MissionState::kHolding);
  h.run_for(2s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kLinkLost);
}

TEST(MissionFailsafe, LinkLostWhilePausedReturnsSinceNoOneCanResume) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kPause);
  h.in.link_up = false;
  h.run_for(85s);
  EXPECT_EQ(h.sm.state(), MissionState::kPaused);
  h.run_for(10s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kLinkLost);
}

TEST(MissionFailsafe, BatteryBelowReserveReturnsAndCriticalLandsEvenOnTheWayHome) {
  MissionHarness h;
  h.fly_to_scanning();
  h.in.battery_fraction = 0.24;
  h.run_for(100ms);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kBatteryLow);
  h.run_for(5s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning) << "the reserve is not asked again on the way home";
  h.in.battery_fraction = 0.09;
  h.run_for(100ms);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  EXPECT_TRUE(h.saw(Reason::kBatteryCritical));
  EXPECT_EQ(h.sm.outcome(), Reason::kBatteryLow) << "the outcome is what ended the scan";
}

TEST(MissionFailsafe, BatteryLowWhilePausedReturns) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kPause);
  h.in.battery_fraction = 0.2;
  h.run_for(100ms);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
}

TEST(MissionFailsafe, NoLidarScanLandsWhereItIs) {
  MissionHarness h;
  h.fly_to_scanning();
  h.sensors_alive = false;
  h.run_for(500ms);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "within lidar_timeout_s";
  h.run_for(200ms);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  EXPECT_EQ(h.sm.outcome(), Reason::kLidarTimeout);
}

TEST(MissionFailsafe, ALidarThatNeverSentCountsFromThePrompt) {
  MissionHarness h;
  h.sensors_alive = false;
  h.sm.start(h.in.now);
  h.run_for(1s);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  EXPECT_EQ(h.sm.outcome(), Reason::kLidarTimeout);
}

TEST(MissionFailsafe, NoCameraFrameReturns) {
  MissionHarness h;
  h.fly_to_scanning();
  h.run_for(3s, [](MissionInputs& in) { in.last_frame = std::chrono::seconds(1); });
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kCameraTimeout);
}

TEST(MissionFailsafe, InvalidOrNonFiniteTelemetryLands) {
  for (int variant = 0; variant < 3; ++variant) {
    MissionHarness h;
    h.fly_to_scanning();
    h.run_for(1s, [variant](MissionInputs& in) {
      if (variant == 0) in.telemetry_valid = false;
      if (variant == 1) in.position.y() = std::nan("");
      if (variant == 2) in.battery_fraction = std::nan("");
    });
    EXPECT_EQ(h.sm.state(), MissionState::kLanding) << "variant " << variant;
    EXPECT_EQ(h.sm.outcome(), Reason::kTelemetryTimeout) << "variant " << variant;
  }
}

TEST(MissionFailsafe, NoSafeTrajectoryHoversAndResumesWhenOneComesBack) {
  MissionHarness h;
  h.fly_to_scanning();
  h.in.trajectory_ok = false;
  h.run_for(100ms);
  ASSERT_EQ(h.sm.state(), MissionState::kHolding);
  EXPECT_EQ(h.sm.hold_reason(), Reason::kPlannerFailed);
  h.run_for(3s);
  h.in.trajectory_ok = true;
  h.run_for(500ms);
  EXPECT_EQ(h.sm.state(), MissionState::kHolding) << "one good plan is not yet a recovery";
  h.run_for(600ms);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  EXPECT_TRUE(h.saw(Reason::kPlannerBack));
}

// The local planner giving viewpoints up during the hover is working through the route: each
// restarts the hover's clock, as many as come (the fire station once had seven behind a wall in
// a row), but only while the hold is younger than planner_hold_max_s.
TEST(MissionFailsafe, ViewpointsGivenUpInTheHoverPutTheReturnOffUntilTheHoldIsTooLong) {
  MissionHarness h;
  h.fly_to_scanning();
  h.in.viewpoints_given_up = 2;  // given up before the hold: no credit for them
  h.run_for(100ms);
  h.in.trajectory_ok = false;
  h.run_for(100ms);
  ASSERT_EQ(h.sm.state(), MissionState::kHolding);
  const mission::MissionConfig c;
  // One give-up every 4 s keeps the hover going, past the old cap of four, up to the bound.
  int give_ups = 0;
  for (double held = 0.1; held + 4.1 < c.planner_hold_max_s; held += 4.1) {
    h.run_for(4s);
    ++h.in.viewpoints_given_up;
    ++give_ups;
    h.run_for(100ms);
    ASSERT_EQ(h.sm.state(), MissionState::kHolding) << "give-up " << give_ups;
  }
  EXPECT_GT(give_ups, 10);
  // Past the bound a give-up no longer restarts the clock: the return comes planner_hover_s
  // after the last one that did.
  h.run_for(4s);
  ++h.in.viewpoints_given_up;
  h.run_for(1200ms);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kPlannerFailed);
}

TEST(MissionFailsafe, ATrajectoryThatFlickersDoesNotPutTheLandingOff) {
  MissionHarness h;
  h.fly_to_scanning();
  h.in.trajectory_ok = false;
  h.run_for(100ms);
  ASSERT_EQ(h.sm.state(), MissionState::kHolding);
  int step = 0;
  h.run_for(5200ms, [&step](MissionInputs& in) { in.trajectory_ok = (++step % 3) == 0; });
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kPlannerFailed);
}

TEST(MissionFailsafe, NoSafeTrajectoryForTooLongReturnsAndLandsWhenTheWayHomeHasNoneEither) {
  MissionHarness h;
  h.fly_to_scanning();
  h.in.trajectory_ok = false;
  h.run_for(5s);
  EXPECT_EQ(h.sm.state(), MissionState::kHolding);
  h.run_for(200ms);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning) << "not down onto what it hovers over";
  EXPECT_EQ(h.sm.outcome(), Reason::kPlannerFailed);
  EXPECT_EQ(h.sm.action(), FlightAction::kReturnHome);
  h.run_for(4500ms);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning) << "the way home gets its own planner_hover_s";
  h.run_for(700ms);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  EXPECT_EQ(h.sm.outcome(), Reason::kPlannerFailed);
  // On the way home as well.
  MissionHarness home;
  home.fly_to_scanning();
  home.command(GroundCommand::kAbort);
  home.in.trajectory_ok = false;
  home.run_for(5200ms);
  EXPECT_EQ(home.sm.state(), MissionState::kLanding);
}

TEST(MissionFailsafe, AWayHomeWhoseTrajectoryFlickersLandsAfterPlannerHover) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kAbort);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  int step = 0;
  h.run_for(5300ms, [&step](MissionInputs& in) { in.trajectory_ok = (++step % 3) == 0; });
  EXPECT_EQ(h.sm.state(), MissionState::kLanding) << "short good spells must not put the landing off";
  EXPECT_TRUE(h.saw(Reason::kPlannerFailed));
}

TEST(MissionFailsafe, AReturnThatGetsNoCloserToHomeLandsWhereItIs) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kAbort);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  // Safe trajectories all along, but the aircraft stays 20 m out (the harness does not move it).
  h.run_for(59s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  h.run_for(1300ms);  // return_progress_s is 60 s (the landing touches down half a second later)
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  EXPECT_EQ(h.sm.action(), FlightAction::kLand);
  EXPECT_TRUE(h.saw(Reason::kNoProgressHome));
  EXPECT_EQ(h.sm.outcome(), Reason::kAbortedFromGround) << "the outcome is why scanning ended";
}

TEST(MissionFailsafe, AStuckReturnOverTheStructureDoesNotLandOnItUntilTheBatteryIsCritical) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kAbort);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  // No progress and no trajectory, over the roof: neither the 60 s rule nor the planner hover
  // lands it there.
  h.run_for(90s, [](MissionInputs& in) {
    in.over_structure = true;
    in.trajectory_ok = false;
  });
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_FALSE(h.saw(Reason::kNoProgressHome));
  EXPECT_FALSE(h.saw(Reason::kPlannerFailed));
  // Off the structure the rules apply again at once (their clocks kept running).
  h.run_for(200ms, [](MissionInputs& in) {
    in.over_structure = false;
    in.trajectory_ok = false;
  });
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  // And over it, a critical battery still lands it: nothing else is left.
  MissionHarness low;
  low.fly_to_scanning();
  low.command(GroundCommand::kAbort);
  low.run_for(200ms, [](MissionInputs& in) {
    in.over_structure = true;
    in.trajectory_ok = false;
    in.battery_fraction = 0.05;
  });
  EXPECT_EQ(low.sm.state(), MissionState::kLanding);
  EXPECT_TRUE(low.saw(Reason::kBatteryCritical));
}

TEST(MissionFailsafe, ASlowReturnThatKeepsGettingCloserIsNotCutShort) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kAbort);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  // 0.1 m/s towards home, with a 4 m detour away from it half way: 1 m closer every 10 s on
  // average, never 60 s without a metre gained.
  double t = 0;
  h.run_for(150s, [&t](MissionInputs& in) {
    t += 0.1;
    const double detour = (t > 60 && t < 80) ? 0.2 * (t - 60) : (t >= 80 && t < 100) ? 4 - 0.2 * (t - 80) : 0;
    in.position.x() = 20 - 0.1 * t + detour;
  });
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_FALSE(h.saw(Reason::kNoProgressHome));
  // A pause does not count against it: the return's clocks start again when it resumes.
  h.command(GroundCommand::kPause);
  ASSERT_EQ(h.sm.state(), MissionState::kPaused);
  h.run_for(120s);
  h.command(GroundCommand::kResume);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  h.run_for(30s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  h.auto_home = true;
  h.run_for(200ms);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  EXPECT_TRUE(h.saw(Reason::kArrivedHome));
}

TEST(MissionFailsafe, GeofenceRadiusAndCeilingReturn) {
  MissionConfig c;
  c.geofence_radius_m = 15;  // the harness's route goes 20 m out
  MissionHarness out(c);
  out.fly_to_scanning();
  EXPECT_EQ(out.sm.state(), MissionState::kReturning);
  EXPECT_EQ(out.sm.outcome(), Reason::kGeofence);

  c = {};
  c.geofence_max_height_m = 30;
  MissionHarness up(c);
  up.fly_to_scanning();
  EXPECT_EQ(up.sm.state(), MissionState::kScanning);
  up.run_for(100ms, [](MissionInputs& in) { in.position.z() = 31; });
  EXPECT_EQ(up.sm.state(), MissionState::kReturning);
  EXPECT_EQ(up.sm.outcome(), Reason::kGeofence);
}

TEST(MissionFailsafe, TargetNeverFoundReturnsAndPausedTimeDoesNotCount) {
  MissionHarness h;
  h.fly_to_scanning();
  h.run_for(30s);
  h.command(GroundCommand::kPause);
  h.run_for(60s);
  h.command(GroundCommand::kResume);
  h.run_for(25s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  h.run_for(10s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kTargetNotFound);
}

TEST(MissionFailsafe, ScanningPastItsTimeLimitReturns) {
  MissionHarness h;
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.command(GroundCommand::kPause);
  h.run_for(100s);  // not counted
  h.command(GroundCommand::kResume);
  h.run_for(890s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  h.run_for(20s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kScanTimeLimit);
}

TEST(MissionFailsafe, ATargetSeenOnceStaysFound) {
  MissionHarness h;
  h.fly_to_scanning();
  h.in.target_in_map = true;
  h.run_for(100ms);
  h.in.target_in_map = false;  // e.g. the window moved off it
  h.run_for(120s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
}

TEST(MissionConfig, RelationsBetweenFieldsAreCheckedByName) {
  EXPECT_TRUE(validate(MissionConfig{}).is_ok());
  MissionConfig c;
  c.battery_critical = 0.3;
  const platform::Status s = validate(c);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("battery_critical"), std::string::npos);
  EXPECT_NE(s.message().find("battery_return_reserve"), std::string::npos);
  c = {};
  c.geofence_radius_m = 1;
  EXPECT_NE(validate(c).message().find("home_radius_m"), std::string::npos);
}

TEST(MissionConfig, TheParameterBlockDescribesEveryFieldWithItsDefault) {
  MissionParams p;
  const platform::ParamBlock& b = p.block();
  EXPECT_EQ(b.module(), "mission");
  EXPECT_EQ(b.specs().size(), 26U);
  for (const auto& spec : b.specs()) EXPECT_FALSE(spec.description.empty()) << spec.name;
  EXPECT_DOUBLE_EQ(p.config.battery_return_reserve, 0.25);
  EXPECT_EQ(p.config.settled_predictions, 3);
  ASSERT_NE(b.find("link_carry_on_s"), nullptr);
  // An override file writes the struct through the registry, and a bad value changes nothing.
  platform::ParamRegistry registry;
  registry.add(p.block());
  ASSERT_TRUE(registry.apply({{"mission", "link_hold_s", 12.0, {}}}).is_ok());
  EXPECT_DOUBLE_EQ(p.config.link_hold_s, 12.0);
  EXPECT_FALSE(registry.apply({{"mission", "battery_critical", 2.0, {}}}).is_ok());
  EXPECT_DOUBLE_EQ(p.config.battery_critical, 0.10);
}

}  // namespace
}  // namespace flyco::mission::test
