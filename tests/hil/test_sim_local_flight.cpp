// SPDX-License-Identifier: Apache-2.0
// HIL: the onboard local flight chain flies a given route round a building with trees on its
// legs, in lockstep with the simulator. The real drivers bring in LiDAR packets (UDP) and move
// the gimbal (CAN); the mapping stage builds the map and exports its clearance grid; the local
// planner (20 Hz) plans on it with nothing known in advance; the control stage (50 Hz) flies
// the simulated aircraft. No collision, every viewpoint passed, the camera pointed as asked.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "hil_scene.hpp"
#include "lockstep_stack.hpp"
#include "orchard_scene.hpp"

namespace flyco::test {
namespace {

using namespace std::chrono_literals;

// Under the sanitizers (ThreadSanitizer runs this 10x slower) the route ends at its third
// viewpoint, past the first pine: every thread and hand-over has run by then, and the test
// stays within the HIL timeout. The full route flies everywhere else.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr std::uint32_t kViewpointsFlown = 3;
#else
constexpr std::uint32_t kViewpointsFlown = 6;
#endif

TEST(SimLocalFlight, FliesARouteThroughTreesWithNoCollisionAndEveryViewpointPassed) {
  hal::sim::World world;
  ASSERT_TRUE(build_orchard(world, kSceneDir));
  sim_app::LockstepStack rig(world);
  rig.enable_mapping({});
  platform::LatestValue<planning::GlobalPath> routes;
  planning::GlobalPath route = route_round_the_station();
  route.count = std::min(route.count, kViewpointsFlown);
  routes.publish(route);
  rig.enable_local_flight({}, {}, routes);
  sim_app::LocalFlight& flight = *rig.local_flight();

  enum class Phase { kAuthority, kTakeOff, kClimb, kFly, kLand, kDone, kFailed } phase = Phase::kAuthority;
  std::string failure;
  ASSERT_TRUE(rig.start([&](platform::Nanos) {
    switch (phase) {
      case Phase::kAuthority:
        if (auto s = rig.fc().request_authority(); !s) {
          failure = s.message();
          phase = Phase::kFailed;
        } else {
          phase = Phase::kTakeOff;
        }
        return;
      case Phase::kTakeOff:
        if (rig.fc().take_off()) phase = Phase::kClimb;
        return;
      case Phase::kClimb:
        if (rig.fc().telemetry().state == hal::FlightState::kInAir) {
          flight.control().set_active(true);
          phase = Phase::kFly;
        }
        return;
      default: return;
    }
  }));
  // Driven on the simulator's thread: the truth about where the aircraft is.
  std::vector<double> closest(route.count, 1e9);
  std::vector<double> pitch_error(route.count, 0), heading_error(route.count, 0);
  double min_clearance = 1e9;
  bool complete = false;
  const platform::Nanos end = rig.run_until(
      [&] {
        const hal::sim::VehicleState& v = rig.sim().vehicle();
        if (v.flight == hal::FlightState::kInAir)
          min_clearance = std::min(min_clearance, world.clearance(v.position, 5.0));
        const hal::sim::SimGimbalState g = rig.sim().gimbal();
        for (std::uint32_t i = 0; i < route.count; ++i) {
          const auto& q = route.points[i];
          const double d = std::hypot(v.position.x - q.x, v.position.y - q.y, v.position.z - q.z);
          if (d < closest[i]) {
            closest[i] = d;
            pitch_error[i] = std::abs(g.pitch_deg - q.pitch * 180 / M_PI);
            heading_error[i] = std::abs(std::remainder(v.yaw + g.yaw_deg * M_PI / 180 - q.yaw, 2 * M_PI)) * 180 / M_PI;
          }
        }
        // Done once the planner has flown the route and the aircraft has settled at its end.
        complete = flight.planner().published_stats().latest().route_complete && std::hypot(v.velocity.x, v.velocity.y) < 0.05;
        return complete || v.collided;
      },
      240s);
  rig.stop();

  const hal::sim::VehicleState& v = rig.sim().vehicle();
  const planning::LocalStageStats& ls = flight.planner().stats();
  const control::ControlStats& cs = flight.control().stats();
  const platform::LoopStats local_loop = rig.local_loop_stats();
  std::printf("local flight: %.1f s simulated; %llu planning cycles (%llu plans, %llu held, %llu failed, %llu kept, %llu brakes), "
              "planning cycle max %.2f ms, grid export max %.2f ms; control rms %.3f m, max %.3f m, %llu watchdog trips; "
              "closest to clutter or building %.2f m\n",
              1e-9 * double(end.count()), (unsigned long long)ls.cycles, (unsigned long long)ls.plans,
              (unsigned long long)ls.held, (unsigned long long)ls.failures, (unsigned long long)ls.kept,
              (unsigned long long)ls.brakes, ls.max_ms, 1e-6 * double(flight.export_cpu_max_ns()), cs.rms_error(), cs.max_error,
              (unsigned long long)cs.watchdog_trips, min_clearance);
  for (std::uint32_t i = 0; i < route.count; ++i)
    std::printf("  viewpoint %u: passed within %.3f m, gimbal pitch off by %.1f deg, camera heading off by %.1f deg\n", i, closest[i],
                pitch_error[i], heading_error[i]);
  if (ls.failures > 0) std::printf("  last planning error: %s\n", flight.planner().last_error().c_str());
  EXPECT_TRUE(failure.empty()) << failure;
  EXPECT_FALSE(v.collided) << "hit object " << v.collided_with;
  EXPECT_TRUE(complete);
  EXPECT_GE(min_clearance, 0.55);
  EXPECT_EQ(ls.viewpoints_passed, route.count);
  for (std::uint32_t i = 0; i < route.count; ++i) {
    EXPECT_LT(closest[i], 0.3) << "viewpoint " << i;
    EXPECT_LT(pitch_error[i], 3.0) << "viewpoint " << i;
    EXPECT_LT(heading_error[i], 5.0) << "viewpoint " << i;
  }
  EXPECT_LT(cs.max_error, 0.3) << "tracking error, control handed over after take-off";
  EXPECT_EQ(ls.brakes, 0U);
  EXPECT_EQ(cs.watchdog_trips, 0U);
  EXPECT_EQ(cs.non_finite, 0U);
  EXPECT_EQ(local_loop.cycles > 0, true);
}

}  // namespace
}  // namespace flyco::test
