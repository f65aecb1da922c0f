// SPDX-License-Identifier: Apache-2.0
// The mission's normal course and the ground's commands: prompt -> take-off -> scan -> return
// -> land -> deliver; completion by coverage with a settled prediction or by nothing left to
// reach; pause, resume and abort.
#include <gtest/gtest.h>

#include <vector>

#include "mission_harness.hpp"

namespace flyco::mission::test {
namespace {

// A new prediction each call, `change_m` from the one before, covering `coverage`.
void predict(MissionHarness& h, double coverage, double change_m) {
  h.in.predictions += 1;
  h.in.predicted_coverage = coverage;
  h.in.prediction_change_m = change_m;
  h.run_for(1s);
}

std::vector<MissionState> states(const MissionStateMachine& sm) {
  std::vector<MissionState> out;
  for (std::uint64_t i = sm.first_event(); i < sm.event_count(); ++i) out.push_back(sm.event(i).to);
  return out;
}

// Completion read off the newest prediction alone, at 0.98 (the defaults until issue 8's
// session 39, which made the windowed rule at 0.97 the default): these tests are about that rule.
MissionConfig newest_prediction_rule() {
  MissionConfig c;
  c.coverage_threshold = 0.98;
  c.completion_window_s = 0;
  return c;
}

TEST(MissionStateMachine, FliesEveryPhaseInOrderAndEndsWhenCoveredAndSettled) {
  MissionHarness h(newest_prediction_rule());
  h.auto_home = true;
  EXPECT_EQ(h.sm.action(), FlightAction::kStayOnGround);
  h.in.target_in_map = true;
  h.fly_to_scanning();
  ASSERT_EQ(h.sm.state(), MissionState::kScanning);
  EXPECT_EQ(h.sm.action(), FlightAction::kFollowRoute);
  h.in.viewpoints_left = 12;
  predict(h, 0.5, std::nan(""));  // the first has nothing to compare with
  predict(h, 0.985, 0.1);
  predict(h, 0.985, 0.1);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "two unchanged predictions are not yet settled";
  predict(h, 0.97, 0.1);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "settled, but 97 % is under the 98 % threshold";
  predict(h, 0.985, 0.1);
  // Settled and covered: return, arrive, land, deliver.
  EXPECT_EQ(h.sm.outcome(), Reason::kScanComplete);
  h.run_for(1s);
  ASSERT_EQ(h.sm.state(), MissionState::kDelivering);
  EXPECT_EQ(h.sm.action(), FlightAction::kStayOnGround);
  h.sm.delivery_finished(h.in.now, true);
  EXPECT_EQ(h.sm.state(), MissionState::kDone);
  const std::vector<MissionState> expected = {MissionState::kPromptReceived, MissionState::kTakingOff, MissionState::kScanning,
                                              MissionState::kReturning,      MissionState::kLanding,   MissionState::kDelivering,
                                              MissionState::kDone};
  EXPECT_EQ(states(h.sm), expected);
  EXPECT_TRUE(h.saw(Reason::kArrivedHome));
  EXPECT_TRUE(h.saw(Reason::kLanded));
  EXPECT_TRUE(h.saw(Reason::kDelivered));
}

TEST(MissionStateMachine, KeepsScanningWhileThePredictionStillChanges) {
  MissionHarness h(newest_prediction_rule());
  h.in.target_in_map = true;
  h.fly_to_scanning();
  predict(h, 0.99, std::nan(""));
  for (int i = 0; i < 10; ++i) predict(h, 0.99, 2.0);  // covered, but the shape keeps moving
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  predict(h, 0.99, 0.1);
  predict(h, 0.99, 2.0);  // a change resets the run
  predict(h, 0.99, 0.1);
  predict(h, 0.99, 0.1);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  predict(h, 0.99, 0.1);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kScanComplete);
}

// Scanning with viewpoints left and a first prediction (nothing to compare it with).
void scan_with_a_first_prediction(MissionHarness& h) {
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.in.viewpoints_left = 5;
  predict(h, 0.5, std::nan(""));
}

TEST(MissionStateMachine, TheWindowedCompletionRidesOverPredictionsThatFlicker) {
  // Every other prediction holds surface gone in the next (rooms seen through a door): 0.97
  // and 0.65 in turn, the quiet ones unchanged, the others not. Read from the newest alone
  // the scan never ends; over a 10 s window with a 0.97 threshold it ends once three
  // predictions in the window were unchanged.
  const auto flicker = [](MissionHarness& h, int pairs) {
    for (int i = 0; i < pairs; ++i) {
      predict(h, 0.97, 0.1);
      predict(h, 0.65, 0.4);
    }
  };
  MissionConfig newest_only = newest_prediction_rule();
  newest_only.coverage_threshold = 0.97;
  MissionHarness a(newest_only);
  scan_with_a_first_prediction(a);
  flicker(a, 10);
  EXPECT_EQ(a.sm.state(), MissionState::kScanning) << "no two unchanged predictions in a row";

  MissionConfig windowed = newest_only;
  windowed.completion_window_s = 10;
  MissionHarness b(windowed);
  scan_with_a_first_prediction(b);
  flicker(b, 2);
  EXPECT_EQ(b.sm.state(), MissionState::kScanning) << "two unchanged in the window";
  predict(b, 0.97, 0.1);
  EXPECT_EQ(b.sm.state(), MissionState::kReturning);
  EXPECT_EQ(b.sm.outcome(), Reason::kScanComplete);

  // The coverage a prediction reached while it was the newest counts, not only its first
  // reading; and what lies before the window does not.
  MissionHarness c(windowed);
  scan_with_a_first_prediction(c);
  for (int i = 0; i < 3; ++i) predict(c, 0.96, 0.1);  // settled, under the threshold
  EXPECT_EQ(c.sm.state(), MissionState::kScanning);
  c.in.predicted_coverage = 0.975;  // images come in: the newest prediction now reads 0.975
  c.run_for(1s);
  EXPECT_EQ(c.sm.state(), MissionState::kReturning);

  MissionHarness d(windowed);
  scan_with_a_first_prediction(d);
  predict(d, 0.99, 0.1);
  d.in.predicted_coverage = 0.6;
  d.run_for(10s);  // the covered prediction leaves the window before any other comes
  for (int i = 0; i < 3; ++i) predict(d, 0.6, 0.1);
  EXPECT_EQ(d.sm.state(), MissionState::kScanning) << "the 0.99 prediction is older than the window";
}

TEST(MissionStateMachine, EndsWhenNoViewpointIsLeftForItsDelayButNotBeforeAnyRoute) {
  MissionHarness h;
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.run_for(20s);  // no route yet (-1): the planner has not answered, nothing ends
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  h.in.viewpoints_left = 0;
  h.run_for(4s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "one empty route may be a replan";
  h.in.viewpoints_left = 3;
  h.run_for(1s);
  h.in.viewpoints_left = 0;
  h.run_for(4s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "the delay restarts when viewpoints come back";
  h.run_for(2s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kNothingReachable);
}

TEST(MissionStateMachine, EndsWhenTheCoverageSaturatesShortOfTheThreshold) {
  // 96-97 % with viewpoints left that add nothing (the house row's eaves): after 60 s without
  // a new best half a percent over the last, the scan ends as saturated. Below 96 %, or while
  // it still rises, it goes on; a prediction that drops it for a moment does not restart the
  // clock, and one whose new surface keeps it under 96 % holds the scan until it is seen.
  MissionHarness h;
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.in.viewpoints_left = 4;
  h.in.predicted_coverage = 0.90;
  h.run_for(70s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "stalled, but under 96 %";
  double c = 0.90;
  h.run_for(60s, [&c](MissionInputs& in) { in.predicted_coverage = c += 0.0001; });  // 0.6 % a minute, still rising
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  h.in.predicted_coverage = 0.965;  // a new best
  h.run_for(40s);
  h.in.predicted_coverage = 0.45;  // one prediction full of surface gone a second later
  h.run_for(1s);
  h.in.predicted_coverage = 0.962;
  h.run_for(15s);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning) << "56 s since the best";
  h.run_for(6s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning) << "the dip did not restart the clock";
  EXPECT_EQ(h.sm.outcome(), Reason::kCoverageSaturated);

  // New surface that stays: under 96 % the scan goes on however long since the best.
  MissionHarness g;
  g.in.target_in_map = true;
  g.fly_to_scanning();
  g.in.viewpoints_left = 4;
  g.in.predicted_coverage = 0.965;
  g.run_for(30s);
  g.in.predicted_coverage = 0.80;
  g.run_for(120s);
  EXPECT_EQ(g.sm.state(), MissionState::kScanning);
}

TEST(MissionStateMachine, PauseHoversAndResumeGoesBackToWhatItWasDoing) {
  MissionHarness h;
  h.in.target_in_map = true;
  h.fly_to_scanning();
  h.command(GroundCommand::kPause);
  ASSERT_EQ(h.sm.state(), MissionState::kPaused);
  EXPECT_EQ(h.sm.action(), FlightAction::kHover);
  h.run_for(30s);
  EXPECT_EQ(h.sm.state(), MissionState::kPaused) << "a pause lasts until resumed";
  h.command(GroundCommand::kResume);
  EXPECT_EQ(h.sm.state(), MissionState::kScanning);
  // Paused on the way home, it resumes the way home.
  h.command(GroundCommand::kAbort);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  h.command(GroundCommand::kPause);
  ASSERT_EQ(h.sm.state(), MissionState::kPaused);
  h.command(GroundCommand::kResume);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.outcome(), Reason::kAbortedFromGround);
}

TEST(MissionStateMachine, AbortReturnsAndASecondAbortLandsWhereItIs) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kAbort);
  ASSERT_EQ(h.sm.state(), MissionState::kReturning);
  EXPECT_EQ(h.sm.action(), FlightAction::kReturnHome);
  h.run_for(5s);
  EXPECT_EQ(h.sm.state(), MissionState::kReturning) << "not home yet";
  h.command(GroundCommand::kAbort);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
  h.run_for(1s);
  EXPECT_EQ(h.sm.state(), MissionState::kDelivering);  // landed where it was (20 m out)
  EXPECT_TRUE(h.saw(Reason::kLanded));
  EXPECT_NEAR(h.in.position.x(), 20, 1e-9);
}

TEST(MissionStateMachine, AbortWhilePausedFromReturningLands) {
  MissionHarness h;
  h.fly_to_scanning();
  h.command(GroundCommand::kAbort);
  h.command(GroundCommand::kPause);
  h.command(GroundCommand::kAbort);
  EXPECT_EQ(h.sm.state(), MissionState::kLanding);
}

TEST(MissionStateMachine, AbortBeforeTakeOffEndsOnTheGround) {
  MissionHarness h;
  ASSERT_TRUE(h.sm.start(h.in.now));
  h.in.command = GroundCommand::kAbort;
  h.sm.step(h.in);
  EXPECT_EQ(h.sm.state(), MissionState::kDone);
  EXPECT_EQ(h.sm.outcome(), Reason::kAbortedFromGround);
  EXPECT_EQ(h.in.flight_state, hal::FlightState::kOnGround);
}

TEST(MissionStateMachine, StartsOnlyFromIdleAndIgnoresCommandsThere) {
  MissionHarness h;
  h.command(GroundCommand::kPause);
  h.command(GroundCommand::kAbort);
  EXPECT_EQ(h.sm.state(), MissionState::kIdle);
  EXPECT_EQ(h.sm.event_count(), 0U);
  EXPECT_TRUE(h.sm.start(h.in.now));
  EXPECT_FALSE(h.sm.start(h.in.now));
}

TEST(MissionStateMachine, TakeOffRefusedOrTooSlowEndsTheMission) {
  MissionHarness refused;
  refused.sm.start(refused.in.now);
  refused.sm.take_off_refused(refused.in.now);
  EXPECT_EQ(refused.sm.state(), MissionState::kDone);
  EXPECT_EQ(refused.sm.outcome(), Reason::kTakeOffFailed);

  // The aircraft never leaves the ground: the harness's take-off is overridden every step.
  MissionHarness stuck;
  stuck.sm.start(stuck.in.now);
  stuck.run_for(29s, [](MissionInputs& in) { in.flight_state = hal::FlightState::kOnGround; });
  EXPECT_EQ(stuck.sm.state(), MissionState::kPromptReceived);
  stuck.run_for(2s, [](MissionInputs& in) { in.flight_state = hal::FlightState::kOnGround; });
  EXPECT_EQ(stuck.sm.state(), MissionState::kDone);
  EXPECT_EQ(stuck.sm.outcome(), Reason::kTakeOffFailed);
}

TEST(MissionStateMachine, EventRingKeepsTheNewestInOrder) {
  MissionHarness h;
  h.fly_to_scanning();
  for (int i = 0; i < 50; ++i) {
    h.command(GroundCommand::kPause);
    h.command(GroundCommand::kResume);
  }
  ASSERT_EQ(h.sm.event_count(), 3U + 100U);
  EXPECT_EQ(h.sm.first_event(), h.sm.event_count() - MissionStateMachine::kEventCapacity);
  for (std::uint64_t i = h.sm.first_event() + 1; i < h.sm.event_count(); ++i) {
    EXPECT_LE(h.sm.event(i - 1).t, h.sm.event(i).t);
    EXPECT_EQ(h.sm.event(i - 1).to, h.sm.event(i).from);
  }
  EXPECT_EQ(h.sm.event(h.sm.event_count() - 1).reason, Reason::kResumedFromGround);
}

TEST(MissionStateMachine, EveryStateActionAndReasonHasAName) {
  for (int s = 0; s <= int(MissionState::kDone); ++s) EXPECT_STRNE(to_string(MissionState(s)), "?");
  for (int a = 0; a <= int(FlightAction::kLand); ++a) EXPECT_STRNE(to_string(FlightAction(a)), "?");
  for (int r = 0; r <= int(Reason::kDeliveryFailed); ++r) EXPECT_STRNE(to_string(Reason(r)), "?");
}

}  // namespace
}  // namespace flyco::mission::test
