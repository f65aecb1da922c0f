// SPDX-License-Identifier: Apache-2.0
// The control stage as the last line before the HAL: it follows a trajectory with finite,
// limited commands; it brakes when the planner asks, when the planner falls silent (watchdog),
// when telemetry goes stale or NaN, and instead of sending a non-finite command; and it sends
// nothing while the mission has not handed it control.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "flyco/control/control_stage.hpp"

namespace flyco::control {
namespace {

using namespace std::chrono_literals;

// Records what reaches the flight controller; telemetry is what the test sets.
class RecordingFc final : public hal::FlightController {
 public:
  platform::Status request_authority() override { return platform::Status::ok(); }
  void release_authority() override {}
  platform::Status take_off() override { return platform::Status::ok(); }
  platform::Status land() override { return platform::Status::ok(); }
  platform::Status command_velocity(const hal::VelocityCommand& c) override {
    commands.push_back(c);
    return platform::Status::ok();
  }
  platform::Status brake() override {
    ++brakes;
    return platform::Status::ok();
  }
  hal::FcTelemetry telemetry() const override { return now; }

  hal::FcTelemetry now;
  std::vector<hal::VelocityCommand> commands;
  int brakes = 0;
};

class RecordingGimbal final : public hal::Gimbal {
 public:
  platform::Status command_angles(double pitch, double yaw, platform::Nanos) override {
    angles.emplace_back(pitch, yaw);
    return platform::Status::ok();
  }
  platform::Status command_rates(double, double) override { return platform::Status::ok(); }
  bool service(platform::Nanos) override { return true; }
  hal::GimbalAttitude attitude() const override { return {}; }
  hal::GimbalLimits limits() const override { return {}; }
  hal::GimbalCounters counters() const override { return {}; }
  std::vector<std::pair<double, double>> angles;
};

// 2 m along x at 3 m height, rest to rest in one piece of 4 s, the gimbal 0.3 rad down.
planning::LocalTrajectory line(platform::Nanos t_start) {
  planning::MincoSnap minco;
  planning::MincoSnap::BoundaryState head = planning::MincoSnap::BoundaryState::Zero(), tail = head;
  head.row(0) << 0, 0, 3, -0.3, 0;
  tail.row(0) << 2, 0, 3, -0.3, 0;
  minco.reset(head, tail, 1);
  EXPECT_TRUE(minco.generate(Eigen::MatrixXd(0, planning::MincoSnap::kDim), Eigen::VectorXd::Constant(1, 4.0)));
  planning::LocalTrajectory t;
  EXPECT_TRUE(planning::store_trajectory(minco, t_start, t));
  return t;
}

struct Rig {
  RecordingFc fc;
  RecordingGimbal gimbal;
  platform::LatestValue<planning::LocalTrajectory> trajectories;
  ControlStage stage{ControlStageConfig{}, fc, &gimbal, trajectories};
  std::uint64_t sequence = 0;

  void telemetry_at(platform::Nanos now, double x) {
    fc.now.t_sample = now;
    fc.now.position = {x, 0, 3};
    fc.now.velocity = {0, 0, 0};
    fc.now.valid = true;
  }
  void publish(planning::LocalTrajectory t, platform::Nanos now) {
    t.t_pub = now;
    t.sequence = ++sequence;
    trajectories.publish(t);
  }
};

TEST(ControlStage, SendsNothingUntilTheMissionHandsOverControl) {
  Rig rig;
  rig.publish(line(0ns), 0ns);
  for (int k = 0; k < 10; ++k) {
    rig.telemetry_at(k * 20ms, 0);
    rig.stage.step(k * 20ms);
  }
  EXPECT_TRUE(rig.fc.commands.empty());
  EXPECT_EQ(rig.fc.brakes, 0);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kInactive);
}

TEST(ControlStage, FollowsTheTrajectoryWithFiniteLimitedCommandsAndAimsTheGimbal) {
  Rig rig;
  rig.stage.set_active(true);
  platform::Nanos now{0};
  rig.publish(line(0ns), 0ns);
  for (int k = 0; k < 100; ++k, now += 20ms) {
    if (k % 2 == 0) rig.publish(line(0ns), now);  // a live planner republishes
    // The aircraft a little behind the reference.
    rig.telemetry_at(now, planning::sample_trajectory(line(0ns), 1e-9 * double(now.count())).position.x() - 0.02);
    rig.stage.step(now);
  }
  ASSERT_EQ(rig.fc.commands.size(), 100U);
  EXPECT_EQ(rig.fc.brakes, 0);
  const TrackerConfig limits;
  for (const auto& c : rig.fc.commands) {
    EXPECT_TRUE(c.velocity.finite());
    EXPECT_LE(std::hypot(c.velocity.x, c.velocity.y, c.velocity.z), limits.max_speed + 1e-12);
    EXPECT_GE(c.velocity.x, 0.0) << "the line goes +x";
  }
  ASSERT_FALSE(rig.gimbal.angles.empty());
  EXPECT_NEAR(rig.gimbal.angles.back().first, -0.3, 1e-6);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kFollowing);
}

TEST(ControlStage, BrakesWhenThePlannerAsksOrFallsSilentOrTelemetryIsBad) {
  Rig rig;
  rig.stage.set_active(true);
  // Nothing planned yet.
  rig.telemetry_at(0ns, 0);
  rig.stage.step(0ns);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kNoTrajectory);
  EXPECT_EQ(rig.fc.brakes, 1);
  // Planner silent for longer than the watchdog: brake, one trip.
  rig.publish(line(0ns), 0ns);
  platform::Nanos now = 20ms;
  for (; now < 1s; now += 20ms) {
    rig.telemetry_at(now, 0);
    rig.stage.step(now);
  }
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kPlannerSilent);
  EXPECT_EQ(rig.stage.stats().watchdog_trips, 1U);
  const std::size_t sent = rig.fc.commands.size();
  EXPECT_EQ(sent, 25U) << "commands up to 500 ms after the last message (20 ms ... 500 ms), then none";
  // The planner asks for a brake.
  planning::LocalTrajectory brake;
  brake.mode = planning::TrajectoryMode::kBrake;
  rig.publish(brake, now);
  rig.telemetry_at(now, 0);
  rig.stage.step(now);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kPlannerBrake);
  // Telemetry stale, then NaN.
  rig.publish(line(now), now);
  rig.stage.step(now + 300ms);  // telemetry from `now`: 300 ms old
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kBadTelemetry);
  rig.telemetry_at(now + 320ms, std::numeric_limits<double>::quiet_NaN());
  rig.stage.step(now + 320ms);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kBadTelemetry);
  EXPECT_EQ(rig.fc.commands.size(), sent) << "no command while braking";
  // All good again: it follows.
  rig.telemetry_at(now + 340ms, 0);
  rig.stage.step(now + 340ms);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kFollowing);
  EXPECT_EQ(rig.fc.commands.size(), sent + 1);
}

TEST(ControlStage, ANonFiniteTrajectoryNeverBecomesACommand) {
  Rig rig;
  rig.stage.set_active(true);
  planning::LocalTrajectory bad = line(0ns);
  bad.coefficients[7] = std::numeric_limits<double>::quiet_NaN();  // a velocity coefficient of x
  bad.coefficients[5] = std::numeric_limits<double>::infinity();   // the t^1 term of x
  rig.publish(bad, 0ns);
  for (int k = 0; k < 5; ++k) {
    rig.telemetry_at(k * 20ms, 0);
    rig.stage.step(k * 20ms);
  }
  EXPECT_TRUE(rig.fc.commands.empty());
  EXPECT_TRUE(rig.gimbal.angles.empty());
  EXPECT_EQ(rig.stage.stats().non_finite, 5U);
  EXPECT_EQ(rig.stage.stats().hold, ControlHold::kNonFiniteCommand);
  EXPECT_EQ(rig.fc.brakes, 5);
}

}  // namespace
}  // namespace flyco::control
