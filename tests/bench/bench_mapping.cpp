// SPDX-License-Identifier: Apache-2.0
// Integrating one 20,000-point LiDAR scan with labels into the local map, on one core: FlyCo's
// OccupancyMap against OctoMap's insertPointCloud on the same points, for a simulated Mid-360
// scan of the default scene and for a real Livox scan (../shared/data/pointclouds/livox_mlcc,
// read at run time, not shipped: it is GPL-licensed). Goal (issue 4): <= 10 ms median for
// occupancy, labels and the incremental distance field (1.5 m) together.
// OctoMap clears along each ray up to 20 m (its maxrange); compare it with the 20 m rows.
#include <benchmark/benchmark.h>

#include <octomap/octomap.h>

#include "flyco/hal/sim/lidar_sim.hpp"
#include "flyco/hal/sim/scene.hpp"
#include "flyco/mapping/distance_field.hpp"
#include "flyco/mapping/occupancy_map.hpp"
#include "pcd_points.hpp"

namespace {

using namespace flyco;
using namespace std::chrono_literals;

constexpr std::size_t kScanPoints = 20'000;

struct Scan {
  std::vector<mapping::LabeledPoint> points;
  Eigen::Vector3f origin;
};

// Consecutive 20k-return scans of the simulated Mid-360 hovering 12 m from the fire station.
const std::vector<Scan>& simulated_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> out;
    hal::sim::Scene scene;
    hal::sim::World world;
    std::uint32_t target = 0;
    if (!hal::sim::load_scene(std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default/scene.toml", scene) ||
        !hal::sim::build_world(scene, world, target))
      return out;
    hal::sim::LidarSim lidar(scene.lidar);
    hal::sim::SensorPose pose;
    pose.position = {12, -3, 4};
    const Eigen::Vector3f origin(12, -3, 4);
    platform::Nanos t{0};
    for (int s = 0; s < 8; ++s) {
      Scan scan;
      scan.origin = origin;
      while (scan.points.size() < kScanPoints) {
        lidar.scan(world, pose, pose, t, t + 1ms, [&](std::span<const hal::LidarPoint> pts, std::uint64_t, std::uint64_t) {
          for (const auto& p : pts) {
            if (p.x == 0 && p.y == 0 && p.z == 0) continue;  // no return
            if (scan.points.size() == kScanPoints) break;
            const Eigen::Vector3f w = origin + Eigen::Vector3f(p.x, p.y, p.z);
            // Label like perception would: the station's points are target.
            scan.points.push_back({w, w.x() > 22 ? mapping::PointLabel::kTarget : mapping::PointLabel::kNonTarget});
          }
        });
        t += 1ms;
      }
      out.push_back(std::move(scan));
    }
    return out;
  }();
  return scans;
}

// Eight 20k-point slices of a real Livox scan, in the sensor's frame.
const std::vector<Scan>& real_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> out;
    std::vector<Eigen::Vector3f> all;
    std::string error;
    if (!bench::read_pcd_xyz(std::string(FLYCO_SOURCE_DIR) + "/../shared/data/pointclouds/livox_mlcc/lidar1_pose10.pcd",
                             all, error)) {
      std::fprintf(stderr, "bench_mapping: %s\n", error.c_str());
      return out;
    }
    for (std::size_t s = 0; s + 1 <= all.size() / kScanPoints && out.size() < 8; ++s) {
      Scan scan;
      scan.origin = Eigen::Vector3f::Zero();
      for (std::size_t i = s * kScanPoints; i < (s + 1) * kScanPoints; ++i)
        scan.points.push_back({all[i], mapping::PointLabel::kNonTarget});
      out.push_back(std::move(scan));
    }
    return out;
  }();
  return scans;
}

const std::vector<Scan>& scans_for(const benchmark::State& state) {
  return state.range(0) == 0 ? simulated_scans() : real_scans();
}

// range(1) == 0: steady state, scans keep arriving from the same place; 1: every scan meets a
// map that has never seen this space (first scan, cold). range(2): free-space carving range in
// metres (8 is FlyCo's default; 20 is what the OctoMap rows carve).
void BM_FlycoMapAndEsdf(benchmark::State& state) {
  const auto& scans = scans_for(state);
  if (scans.empty()) {
    state.SkipWithError("no scan data");
    return;
  }
  const bool cold = state.range(1) != 0;
  mapping::OccupancyMapConfig config;
  config.max_clear_range = float(state.range(2));
  auto map = std::make_unique<mapping::OccupancyMap>(config);
  map->recenter(scans.front().origin);
  auto field = std::make_unique<mapping::DistanceField>(*map);
  std::size_t k = 0;
  bool overflow = false;
  for (auto _ : state) {
    if (cold) {
      state.PauseTiming();
      field.reset();
      map = std::make_unique<mapping::OccupancyMap>(config);
      map->recenter(scans.front().origin);
      field = std::make_unique<mapping::DistanceField>(*map);
      state.ResumeTiming();
    }
    const Scan& scan = scans[k++ % scans.size()];
    benchmark::DoNotOptimize(map->integrate(scan.points, scan.origin));
    overflow |= field->update().queue_overflow;
  }
  if (overflow) state.SkipWithError("distance-field queue overflowed");
  state.SetLabel(std::string(state.range(0) == 0 ? "simulated Mid-360, default scene" : "real Livox scan (mlcc)") +
                 (cold ? ", first scan" : ", steady state") + ", carving " + std::to_string(state.range(2)) + " m");
}
BENCHMARK(BM_FlycoMapAndEsdf)->ArgsProduct({{0, 1}, {0, 1}, {8, 20}})->Unit(benchmark::kMillisecond);

void BM_OctomapInsert(benchmark::State& state) {
  const auto& scans = scans_for(state);
  if (scans.empty()) {
    state.SkipWithError("no scan data");
    return;
  }
  octomap::OcTree tree(0.1);
  std::size_t k = 0;
  for (auto _ : state) {
    const Scan& scan = scans[k++ % scans.size()];
    octomap::Pointcloud cloud;
    for (const auto& p : scan.points) cloud.push_back(p.position.x(), p.position.y(), p.position.z());
    tree.insertPointCloud(cloud, octomap::point3d(scan.origin.x(), scan.origin.y(), scan.origin.z()), 20.0);
  }
  state.SetLabel(state.range(0) == 0 ? "simulated Mid-360, default scene" : "real Livox scan (mlcc)");
}
BENCHMARK(BM_OctomapInsert)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(8);

}  // namespace

BENCHMARK_MAIN();
