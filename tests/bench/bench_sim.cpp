// SPDX-License-Identifier: Apache-2.0
// Simulator throughput: LiDAR rays per second on one core (goal >= 2 M/s, ten times the Mid-360's
// rate), camera render time at 640x360 (goal <= 20 ms), and how much faster than real time a
// take-off, 60 s of flight and a landing run in lockstep with the onboard drivers (goal >= 10x).
// Scene: the default scene's fire station and a pine tree on the ground.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "lockstep_stack.hpp"

namespace {

using namespace std::chrono_literals;
using namespace flyco;

const hal::sim::World& scene() {
  static hal::sim::World world;
  static const bool built = [] {
    const platform::Status s = sim_app::build_test_world(world, std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default");
    if (!s) std::fprintf(stderr, "bench_sim: %s\n", s.message().c_str());
    return s.is_ok();
  }();
  (void)built;
  return world;
}

void BM_LidarRays(benchmark::State& state) {
  const auto& world = scene();
  hal::sim::LidarSim lidar({});
  hal::sim::SensorPose pose;
  pose.position = {12, -3, 4};  // 13 m west of the fire station, among the trees
  std::int64_t step = 0;
  const std::uint64_t start_rays = lidar.rays_cast();
  for (auto _ : state) {
    lidar.scan(world, pose, pose, platform::Nanos{10ms * step}, platform::Nanos{10ms * (step + 1)},
               [](std::span<const hal::LidarPoint> pts, std::uint64_t, std::uint64_t) { benchmark::DoNotOptimize(pts.data()); });
    ++step;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(lidar.rays_cast() - start_rays));
  state.SetLabel("items/s = rays/s; 10 ms of scan per iteration");
}
BENCHMARK(BM_LidarRays)->Unit(benchmark::kMicrosecond);

void BM_CameraRender(benchmark::State& state) {
  const auto& world = scene();
  hal::sim::CameraSim camera({.width = 640, .height = 360});
  hal::sim::SensorPose pose;
  pose.position = {5, 0, 6};
  // Looking east at the station, pitched 15 deg down.
  const double th = -15 * M_PI / 180;
  const std::array<double, 3> fwd{std::cos(th), 0, std::sin(th)}, right{0, -1, 0};
  const std::array<double, 3> down{fwd[1] * right[2] - fwd[2] * right[1], fwd[2] * right[0] - fwd[0] * right[2],
                                   fwd[0] * right[1] - fwd[1] * right[0]};
  pose.rotation = {right[0], down[0], fwd[0], right[1], down[1], fwd[1], right[2], down[2], fwd[2]};
  const bool all = state.range(0) != 0;
  hal::sim::RenderedImage img;
  for (auto _ : state) {
    camera.render(world, pose, {.colour = true, .object_ids = all, .depth = all}, img);
    benchmark::DoNotOptimize(img.bgr.data());
  }
  state.SetLabel(all ? "colour + object ids + depth" : "colour");
}
BENCHMARK(BM_CameraRender)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Take-off, 60 s circling at 1 m/s with the gimbal tracking, landing; the real LiDAR driver
// decodes the full 200 kpts/s UDP stream throughout.
void BM_LockstepFlight(benchmark::State& state) {
  const auto& world = scene();
  double sim_s = 0, wall_s = 0;
  for (auto _ : state) {
    sim_app::LockstepStack rig(world);
    enum class Phase { kStart, kClimb, kCircle, kLand } phase = Phase::kStart;
    platform::Nanos circle_start{0};
    auto control = [&](platform::Nanos now) {
      const hal::FcTelemetry t = rig.fc().telemetry();
      switch (phase) {
        case Phase::kStart:
          if (rig.fc().request_authority() && rig.fc().take_off()) phase = Phase::kClimb;
          break;
        case Phase::kClimb:
          if (t.state == hal::FlightState::kInAir) {
            phase = Phase::kCircle;
            circle_start = now;
          }
          break;
        case Phase::kCircle: {
          const double a = double((now - circle_start).count()) / 1e9 / 5.0;  // 1 m/s on r = 5 m
          (void)rig.fc().command_velocity({{-std::sin(a), std::cos(a), 0}, 0.2});
          (void)rig.gimbal().command_angles(-0.5, 0.3 * std::sin(a), 200ms);
          if (now - circle_start > 60s) {
            (void)rig.fc().land();
            phase = Phase::kLand;
          }
          break;
        }
        case Phase::kLand: break;
      }
    };
    if (auto s = rig.start(control); !s) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    const auto wall_start = std::chrono::steady_clock::now();
    const auto end = rig.run_until(
        [&] { return phase == Phase::kLand && rig.sim().vehicle().flight == hal::FlightState::kOnGround; }, 200s);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    sim_s = double(end.count()) / 1e9;
    rig.stop();
    if (rig.sim().vehicle().collided) state.SkipWithError("collided");
  }
  state.counters["sim_s"] = sim_s;
  state.counters["wall_s"] = wall_s;
  state.counters["x_real_time"] = sim_s / wall_s;
}
BENCHMARK(BM_LockstepFlight)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
