// SPDX-License-Identifier: Apache-2.0
// Integrating one 20,000-point LiDAR scan with labels into the local map, on one core: FlyCo's
// OccupancyMap against OctoMap's insertPointCloud on the same points, and FlyCo's distance
// field against DynamicEDT3D fed the same occupancy changes, for a simulated Mid-360 scan of
// the default scene and for a real Livox scan (../shared/data/pointclouds/livox_mlcc, read at
// run time, not shipped: it is GPL-licensed). Goal (issue 4): <= 10 ms median for occupancy,
// labels and the incremental distance field (1.5 m) together.
// OctoMap clears along each ray up to 20 m (its maxrange); compare it with the 20 m rows.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>

#include <dynamicEDT3D/dynamicEDT3D.h>
#include <octomap/octomap.h>

#include "flyco/hal/sim/lidar_sim.hpp"
#include "flyco/hal/sim/scene.hpp"
#include "flyco/mapping/clearance_export.hpp"
#include "flyco/mapping/unseen_obstacles.hpp"
#include "flyco/mapping/distance_field.hpp"
#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/mapping/seen_free_grid.hpp"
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
  if (!cold) {  // steady state: the map has seen every scan of the set once already
    for (const Scan& scan : scans) {
      map->integrate(scan.points, scan.origin);
      field->update();
    }
  }
  std::size_t k = 0;
  bool overflow = false;
  double changed = 0, raised = 0, lowered = 0, visits = 0, walked = 0;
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
    const mapping::IntegrationStats integrated = map->integrate(scan.points, scan.origin);
    const mapping::DistanceUpdateStats updated = field->update();
    overflow |= updated.queue_overflow;
    changed += double(integrated.became_free + integrated.became_occupied);
    visits += double(integrated.hits + integrated.misses);
    walked += double(integrated.walked);
    raised += updated.raised;
    lowered += updated.lowered;
  }
  // Per scan: voxels updated, occupancy flips handed to the distance field, and its wave sizes.
  state.counters["voxels"] = benchmark::Counter(visits, benchmark::Counter::kAvgIterations);
  state.counters["walked"] = benchmark::Counter(walked, benchmark::Counter::kAvgIterations);
  state.counters["flips"] = benchmark::Counter(changed, benchmark::Counter::kAvgIterations);
  state.counters["raised"] = benchmark::Counter(raised, benchmark::Counter::kAvgIterations);
  state.counters["lowered"] = benchmark::Counter(lowered, benchmark::Counter::kAvgIterations);
  if (overflow) state.SkipWithError("distance-field queue overflowed");
  state.SetLabel(std::string(state.range(0) == 0 ? "simulated Mid-360, default scene" : "real Livox scan (mlcc)") +
                 (cold ? ", first scan" : ", steady state") + ", carving " + std::to_string(state.range(2)) + " m");
}
// The minimum over repetitions is reported next to the median: this machine is a noisy VM and
// the minimum shows what the code costs when nothing else competes for the caches.
BENCHMARK(BM_FlycoMapAndEsdf)
    ->ArgsProduct({{0, 1}, {0, 1}, {8, 20}})
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });

// The distance-field update alone, on the occupancy changes of each scan: FlyCo's field, and
// DynamicEDT3D (the dynamic brushfire of Lau et al., the Debian package) on a grid of the same
// window, both capped at 1.5 m. range(1) as above; occupancy integration is not timed.
template <class Field>
void run_esdf_only(benchmark::State& state, Field& field, std::unique_ptr<mapping::OccupancyMap>& map,
                   const std::vector<Scan>& scans, bool cold, const std::function<void()>& reset) {
  if (!cold) {
    for (const Scan& scan : scans) {
      map->integrate(scan.points, scan.origin);
      field.apply(*map);
    }
  }
  std::size_t k = 0;
  double flips = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (cold) reset();
    const Scan& scan = scans[k++ % scans.size()];
    map->integrate(scan.points, scan.origin);
    flips += double(map->changed_voxels().size());
    state.ResumeTiming();
    field.apply(*map);
  }
  state.counters["flips"] = benchmark::Counter(flips, benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(state.range(0) == 0 ? "simulated Mid-360, default scene" : "real Livox scan (mlcc)") +
                 (cold ? ", first scan" : ", steady state"));
}

constexpr float kEsdfRange = 1.5F;  // m

struct FlycoField {
  std::unique_ptr<mapping::DistanceField> field;
  void apply(const mapping::OccupancyMap&) { field->update(); }
};

struct Edt3dField {
  std::unique_ptr<DynamicEDT3D> edt;
  void apply(const mapping::OccupancyMap& map) {
    const Eigen::Vector3i o = map.window_origin();
    for (const Eigen::Vector3i& v : map.changed_voxels()) {
      const Eigen::Vector3i r = v - o;
      if (map.occupied(v)) {
        edt->occupyCell(r.x(), r.y(), r.z());
      } else {
        edt->clearCell(r.x(), r.y(), r.z());
      }
    }
    edt->update(true);
  }
};

void BM_FlycoEsdfOnly(benchmark::State& state) {
  const auto& scans = scans_for(state);
  if (scans.empty()) return state.SkipWithError("no scan data");
  auto map = std::make_unique<mapping::OccupancyMap>(mapping::OccupancyMapConfig{});
  map->recenter(scans.front().origin);
  FlycoField field{std::make_unique<mapping::DistanceField>(*map, mapping::DistanceFieldConfig{.max_distance = kEsdfRange})};
  run_esdf_only(state, field, map, scans, state.range(1) != 0, [&] {
    field.field.reset();
    map = std::make_unique<mapping::OccupancyMap>(mapping::OccupancyMapConfig{});
    map->recenter(scans.front().origin);
    field.field = std::make_unique<mapping::DistanceField>(*map, mapping::DistanceFieldConfig{.max_distance = kEsdfRange});
  });
}
// Fixed iteration counts: each timed update sits between untimed integrations, so the library's
// default of running until 0.5 s were timed would integrate thousands of scans.
BENCHMARK(BM_FlycoEsdfOnly)->Args({0, 0})->Args({1, 0})->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK(BM_FlycoEsdfOnly)->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->Iterations(8);

void BM_DynamicEdt3dOnly(benchmark::State& state) {
  const auto& scans = scans_for(state);
  if (scans.empty()) return state.SkipWithError("no scan data");
  auto map = std::make_unique<mapping::OccupancyMap>(mapping::OccupancyMapConfig{});
  map->recenter(scans.front().origin);
  const Eigen::Vector3i size = map->config().size_voxels;
  const int cap = int(kEsdfRange / map->resolution());
  auto fresh = [&] {
    auto edt = std::make_unique<DynamicEDT3D>(cap * cap);
    edt->initializeEmpty(size.x(), size.y(), size.z(), true);
    return edt;
  };
  Edt3dField field{fresh()};
  run_esdf_only(state, field, map, scans, state.range(1) != 0, [&] {
    map = std::make_unique<mapping::OccupancyMap>(mapping::OccupancyMapConfig{});
    map->recenter(scans.front().origin);
    field.edt = fresh();
  });
}
// Re-creating DynamicEDT3D's 256 x 256 x 128 grid for every cold iteration takes seconds.
BENCHMARK(BM_DynamicEdt3dOnly)->Args({0, 0})->Args({1, 0})->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK(BM_DynamicEdt3dOnly)->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->Iterations(4);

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

// Exporting the local planner's clearance grid (22.4 x 22.4 x 9.6 m at 0.2 m, 602k cells) from
// the steady-state map of the simulated scans: what the mapping thread adds per scan once
// local planning runs.
// The map and field after every simulated scan; false (and the state told) without scan data.
struct SteadyMap {
  std::unique_ptr<mapping::OccupancyMap> map;
  std::unique_ptr<mapping::DistanceField> field;
};
bool steady_map(benchmark::State& state, SteadyMap& out) {
  const auto& scans = simulated_scans();
  if (scans.empty()) {
    state.SkipWithError("no scan data");
    return false;
  }
  out.map = std::make_unique<mapping::OccupancyMap>(mapping::OccupancyMapConfig{});
  out.map->recenter(scans.front().origin);
  out.field = std::make_unique<mapping::DistanceField>(*out.map);
  for (const Scan& scan : scans) {
    out.map->integrate(scan.points, scan.origin);
    out.field->update();
  }
  return true;
}

void BM_ClearanceExport(benchmark::State& state) {
  SteadyMap m;
  if (!steady_map(state, m)) return;
  topics::ClearanceGrid grid;
  for (auto _ : state) {
    mapping::export_clearance(*m.map, *m.field, simulated_scans().front().origin, grid);
    benchmark::DoNotOptimize(grid);
  }
  state.SetLabel("602k cells round the drone, simulated Mid-360 map of the default scene");
}
BENCHMARK(BM_ClearanceExport)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The unseen obstacles the scan mission adds to that grid on the mapping thread: a predicted
// roof of 8 x 6 m (4,800 points at 0.1 m) 2 m under the drone where the map has not looked,
// and (Arg 1) the blind floor over a 20 x 20 m footprint as well. The grid is copied back to
// the export before each call (a 1.2 MB copy, inside the timing).
void BM_UnseenObstacles(benchmark::State& state) {
  SteadyMap m;
  if (!steady_map(state, m)) return;
  const Eigen::Vector3f drone = simulated_scans().front().origin + Eigen::Vector3f(0, 0, 6);
  topics::ClearanceGrid exported, grid;
  mapping::export_clearance(*m.map, *m.field, drone, exported);
  std::vector<Eigen::Vector3f> roof;
  for (float x = -4; x <= 4; x += 0.1F)
    for (float y = -3; y <= 3; y += 0.1F) roof.push_back(drone + Eigen::Vector3f(x, y, -2));
  const bool floor = state.range(0) == 1;
  const Eigen::AlignedBox2f footprint(drone.head<2>().array() - 10.0F, drone.head<2>().array() + 10.0F);
  mapping::UnseenObstacles unseen;
  std::size_t seeds = 0, lowered = 0;
  for (auto _ : state) {
    grid = exported;
    unseen.begin(grid);
    unseen.add_predicted(roof, grid);
    if (floor) unseen.add_blind_floor(drone, footprint, drone.z(), grid);
    unseen.lower(grid);
    seeds = unseen.last().predicted_seeds + unseen.last().floor_seeds;
    lowered = unseen.last().lowered_cells;
    benchmark::DoNotOptimize(grid);
  }
  state.counters["seeds"] = double(seeds);
  state.counters["lowered_cells"] = double(lowered);
  state.SetLabel(floor ? "predicted roof and blind floor" : "predicted roof");
}
BENCHMARK(BM_UnseenObstacles)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The scan mission's once-a-second update of the seen-free grid (0.5 m cells) on the mapping
// thread: the cells within the rays' reach of the drone (max_clear_range + 1 m, the whole
// window's height), the steady-state map of the simulated scans. Arg 1: the same region again,
// every cell already free or not (the steady state after the first pass). Once a second, next
// to the 10 Hz scan integration.
void BM_SeenFreeUpdate(benchmark::State& state) {
  SteadyMap m;
  if (!steady_map(state, m)) return;
  const Eigen::Vector3f drone = simulated_scans().front().origin;
  mapping::SeenFreeGrid grid({}, m.map->resolution());
  grid.anchor(drone);
  const float reach = m.map->config().max_clear_range + 1.0F;
  const Eigen::AlignedBox3f region(drone.array() - reach, drone.array() + reach);
  if (state.range(0) == 1) grid.update(*m.map, region);
  mapping::SeenFreeUpdate u;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      state.PauseTiming();
      grid.anchor(drone);
      state.ResumeTiming();
    }
    u = grid.update(*m.map, region);
    benchmark::DoNotOptimize(u);
  }
  state.counters["cells"] = double(u.cells_visited);
  state.counters["free_cells"] = double(grid.free_cells());
  state.SetLabel(state.range(0) == 0 ? "first pass" : "again");
}
BENCHMARK(BM_SeenFreeUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
