// SPDX-License-Identifier: Apache-2.0
// The local planning stage (20 Hz) and the control stage (50 Hz) flying the simulator's vehicle
// model (first-order velocity response, acceleration limit, drag, wind) along a route, stepped
// deterministically on one thread. Calm air: the aircraft passes every viewpoint. Wind (a 4 m/s
// mean with gusts): the observer's disturbance estimate cuts the tracking error against the
// same PID without it; both figures are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "box_world.hpp"
#include "flyco/control/control_stage.hpp"
#include "flyco/hal/sim/vehicle_sim.hpp"
#include "flyco/planning/local_planning_stage.hpp"

namespace flyco::control {
namespace {

using namespace std::chrono_literals;

// The vehicle model behind the FlightController interface, on the test's own clock.
class VehicleLink final : public hal::FlightController {
 public:
  explicit VehicleLink(hal::sim::VehicleSim& vehicle) : vehicle_(vehicle) {}
  platform::Status request_authority() override { return platform::Status::ok(); }
  void release_authority() override {}
  platform::Status take_off() override { return vehicle_.take_off() ? platform::Status::ok() : platform::Status::error("not on the ground"); }
  platform::Status land() override { return vehicle_.land() ? platform::Status::ok() : platform::Status::error("not in the air"); }
  platform::Status command_velocity(const hal::VelocityCommand& c) override {
    if (!c.velocity.finite() || !std::isfinite(c.yaw_rate)) ++non_finite;
    top_speed = std::max(top_speed, std::hypot(c.velocity.x, c.velocity.y, c.velocity.z));
    top_climb = std::max(top_climb, std::abs(c.velocity.z));
    top_yaw_rate = std::max(top_yaw_rate, std::abs(c.yaw_rate));
    vehicle_.command(c);
    return platform::Status::ok();
  }
  platform::Status brake() override {
    vehicle_.command({});
    return platform::Status::ok();
  }
  hal::FcTelemetry telemetry() const override {
    const hal::sim::VehicleState& s = vehicle_.state();
    hal::FcTelemetry t;
    t.t_sample = now;
    t.position = s.position;
    t.velocity = s.velocity;
    t.attitude = {std::cos(s.yaw / 2), 0, 0, std::sin(s.yaw / 2)};
    t.state = s.flight;
    t.have_authority = true;
    t.valid = true;
    return t;
  }
  platform::Nanos now{0};
  // What reached the "flight controller".
  double top_speed = 0, top_climb = 0, top_yaw_rate = 0;
  int non_finite = 0;

 private:
  hal::sim::VehicleSim& vehicle_;
};

planning::GlobalPath zigzag() {
  planning::GlobalPath p;
  const planning::GlobalPathPoint points[] = {{5, 0, 3, -0.3F, 0.2F, 0},   {10, 3, 3, -0.3F, 0.6F, 1},
                                              {15, 0, 3.5F, -0.4F, -0.4F, 2}, {20, 3, 3, -0.2F, 0.5F, 3},
                                              {25, 0, 3, -0.3F, 0.0F, 4}};
  for (const auto& q : points) p.points[p.count++] = q;
  p.cycle = 1;
  return p;
}

struct FlightResult {
  double rms = 0, max = 0;
  double top_speed = 0, top_climb = 0, top_yaw_rate = 0;  // commanded
  int non_finite = 0;
  hal::Vec3 end_position, end_velocity;
  bool braking = false;
  ControlHold hold = ControlHold::kInactive;
  std::uint32_t viewpoints_passed = 0;
  double worst_viewpoint_miss = 0;  // m, the aircraft's closest approach to its worst viewpoint
  bool complete = false;
  std::uint64_t brakes = 0;
};

FlightResult fly(hal::sim::VehicleConfig vehicle_config, bool use_observer, const planning::LocalPlannerMap& map,
                 const planning::GlobalPath& route, platform::Nanos limit = std::chrono::seconds(90)) {
  hal::sim::VehicleSim vehicle(vehicle_config, {0, 0, 0}, 0);
  VehicleLink fc(vehicle);
  planning::LocalPlanningStage planner;
  ControlStageConfig control_config;
  control_config.tracker.use_observer = use_observer;
  ControlStage control(control_config, fc, nullptr, planner.output());
  std::vector<double> closest(route.count, 1e9);

  vehicle.take_off();
  platform::Nanos now{0};
  const platform::Nanos step = 2ms;
  while (vehicle.state().flight != hal::FlightState::kInAir && now < 10s) {
    vehicle.step(1e-3 * double(step.count()) * 1e-6, nullptr);
    now += step;
  }
  control.set_active(true);
  const platform::Nanos end = now + limit;
  for (; now < end && !(planner.stats().route_complete && now.count() % 1000000000 == 0 &&
                        vehicle.state().velocity.x * vehicle.state().velocity.x < 1e-4);
       now += step) {
    fc.now = now;
    const hal::sim::VehicleState& s = vehicle.state();
    if (now.count() % 50'000'000 == 0) {
      planning::LocalState measured;
      measured.position = {s.position.x, s.position.y, s.position.z};
      measured.velocity = {s.velocity.x, s.velocity.y, s.velocity.z};
      measured.yaw = s.yaw;
      (void)planner.run_cycle(measured, route, map, now);
    }
    if (now.count() % 20'000'000 == 0) control.step(now);
    vehicle.step(1e-9 * double(step.count()), nullptr);
    for (std::uint32_t i = 0; i < route.count; ++i)
      closest[i] = std::min(closest[i], std::hypot(s.position.x - route.points[i].x, s.position.y - route.points[i].y,
                                                   s.position.z - route.points[i].z));
  }
  FlightResult r;
  r.rms = control.stats().rms_error();
  r.max = control.stats().max_error;
  r.viewpoints_passed = planner.stats().viewpoints_passed;
  r.complete = planner.stats().route_complete;
  r.brakes = planner.stats().brakes;
  for (double c : closest) r.worst_viewpoint_miss = std::max(r.worst_viewpoint_miss, c);
  r.top_speed = fc.top_speed;
  r.top_climb = fc.top_climb;
  r.top_yaw_rate = fc.top_yaw_rate;
  r.non_finite = fc.non_finite;
  r.end_position = vehicle.state().position;
  r.end_velocity = vehicle.state().velocity;
  r.braking = planner.stats().braking;
  r.hold = control.stats().hold;
  return r;
}

TEST(ClosedLoop, CalmAirPassesEveryViewpoint) {
  const FlightResult r = fly({}, true, test::BoxWorld{}, zigzag());
  std::printf("calm: tracking error rms %.3f m, max %.3f m; worst viewpoint miss %.3f m; top speed %.2f m/s\n", r.rms, r.max,
              r.worst_viewpoint_miss, r.top_speed);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.viewpoints_passed, 5U);
  EXPECT_EQ(r.brakes, 0U);
  // 0.06 m since long legs are split into pieces (LocalPlannerConfig::max_piece_length) and the
  // zigzag is flown near the speed limit; the bar was 0.05 when each leg's one piece kept it slower.
  EXPECT_LT(r.rms, 0.07);
  EXPECT_LT(r.worst_viewpoint_miss, 0.1);
}

TEST(ClosedLoop, TheObserverReducesTrackingErrorInGustyWind) {
  hal::sim::VehicleConfig windy;
  windy.mean_wind = {0, 4.0, 0};  // from the south, across most of the route
  windy.gust_sigma = 1.5;
  windy.gust_time_constant = 2.0;
  windy.seed = 7;
  const test::BoxWorld open;
  const FlightResult pid = fly(windy, false, open, zigzag()), eso = fly(windy, true, open, zigzag());
  std::printf("gusty wind (4 m/s mean, 1.5 m/s gusts): tracking error rms %.3f m with PID, %.3f m with PID + ESO (%.0f%% less); "
              "max %.3f m vs %.3f m; worst viewpoint miss %.3f m vs %.3f m\n",
              pid.rms, eso.rms, 100 * (1 - eso.rms / pid.rms), pid.max, eso.max, pid.worst_viewpoint_miss, eso.worst_viewpoint_miss);
  EXPECT_TRUE(pid.complete);
  EXPECT_TRUE(eso.complete);
  EXPECT_LT(eso.rms, 0.7 * pid.rms);
  EXPECT_LT(eso.max, pid.max);
}

// A wall with no way round across the route, seen from the start: the planner cannot pass it, so
// the aircraft flies what it can and then brakes and hovers short of the wall; nothing the
// flight controller receives breaks a limit or is non-finite.
TEST(ClosedLoop, AWallAcrossTheRouteEndsInABrakeShortOfItWithEveryCommandWithinLimits) {
  const test::BoxWorld walled({{{12, -30, -5}, {12.4, 30, 30}}});
  const FlightResult r = fly({}, true, walled, zigzag(), 30s);
  const TrackerConfig limits;
  std::printf("wall: stopped at x = %.2f m (the wall at 12 m), %.3f m/s; commands: top speed %.2f m/s, climb %.2f m/s, "
              "yaw rate %.1f deg/s\n",
              r.end_position.x, std::hypot(r.end_velocity.x, r.end_velocity.y, r.end_velocity.z), r.top_speed, r.top_climb,
              r.top_yaw_rate * 180 / M_PI);
  EXPECT_TRUE(r.braking);
  EXPECT_EQ(r.hold, ControlHold::kPlannerBrake);
  EXPECT_LT(r.end_position.x, 12 - 0.55);
  EXPECT_GT(r.end_position.x, 8.0) << "it flew the part of the route it could";
  EXPECT_LT(std::hypot(r.end_velocity.x, r.end_velocity.y, r.end_velocity.z), 0.05) << "hovering";
  EXPECT_LE(r.top_speed, limits.max_speed + 1e-9);
  EXPECT_LE(r.top_climb, limits.max_climb_rate + 1e-9);
  EXPECT_LE(r.top_yaw_rate, limits.max_yaw_rate + 1e-9);
  EXPECT_EQ(r.non_finite, 0);
}

}  // namespace
}  // namespace flyco::control
