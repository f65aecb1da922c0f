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
  std::uint32_t viewpoints_passed = 0;
  double worst_viewpoint_miss = 0;  // m, the aircraft's closest approach to its worst viewpoint
  bool complete = false;
  std::uint64_t brakes = 0;
};

FlightResult fly(hal::sim::VehicleConfig vehicle_config, bool use_observer) {
  hal::sim::VehicleSim vehicle(vehicle_config, {0, 0, 0}, 0);
  VehicleLink fc(vehicle);
  planning::LocalPlanningStage planner;
  ControlStageConfig control_config;
  control_config.tracker.use_observer = use_observer;
  ControlStage control(control_config, fc, nullptr, planner.output());
  const test::BoxWorld open;
  const planning::GlobalPath route = zigzag();
  std::vector<double> closest(route.count, 1e9);

  vehicle.take_off();
  platform::Nanos now{0};
  const platform::Nanos step = 2ms;
  while (vehicle.state().flight != hal::FlightState::kInAir && now < 10s) {
    vehicle.step(1e-3 * double(step.count()) * 1e-6, nullptr);
    now += step;
  }
  control.set_active(true);
  const platform::Nanos end = now + 90s;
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
      (void)planner.run_cycle(measured, route, open, now);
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
  return r;
}

TEST(ClosedLoop, CalmAirPassesEveryViewpoint) {
  const FlightResult r = fly({}, true);
  std::printf("calm: tracking error rms %.3f m, max %.3f m; worst viewpoint miss %.3f m\n", r.rms, r.max, r.worst_viewpoint_miss);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.viewpoints_passed, 5U);
  EXPECT_EQ(r.brakes, 0U);
  EXPECT_LT(r.rms, 0.05);
  EXPECT_LT(r.worst_viewpoint_miss, 0.1);
}

TEST(ClosedLoop, TheObserverReducesTrackingErrorInGustyWind) {
  hal::sim::VehicleConfig windy;
  windy.mean_wind = {0, 4.0, 0};  // from the south, across most of the route
  windy.gust_sigma = 1.5;
  windy.gust_time_constant = 2.0;
  windy.seed = 7;
  const FlightResult pid = fly(windy, false), eso = fly(windy, true);
  std::printf("gusty wind (4 m/s mean, 1.5 m/s gusts): tracking error rms %.3f m with PID, %.3f m with PID + ESO (%.0f%% less); "
              "max %.3f m vs %.3f m; worst viewpoint miss %.3f m vs %.3f m\n",
              pid.rms, eso.rms, 100 * (1 - eso.rms / pid.rms), pid.max, eso.max, pid.worst_viewpoint_miss, eso.worst_viewpoint_miss);
  EXPECT_TRUE(pid.complete);
  EXPECT_TRUE(eso.complete);
  EXPECT_LT(eso.rms, 0.7 * pid.rms);
  EXPECT_LT(eso.max, pid.max);
}

}  // namespace
}  // namespace flyco::control
