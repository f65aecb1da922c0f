// SPDX-License-Identifier: Apache-2.0
// The prediction-movement measure the scan loop computes once per prediction on the global
// thread (planning::surface_change: samples against the other surface's triangles), beside the
// sample-to-sample chamfer distance it replaced, on the default scene's fire station: 2000
// samples of the mesh against the same mesh refined by up to 4 cm.
//
//   ./build/host-release/tests/bench/bench_surface_change
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "flyco/planning/global_planner.hpp"
#include "flyco/planning/surface_change.hpp"
#include "planner_scene.hpp"
#include "route_consistency.hpp"

namespace {

using namespace flyco;

struct Pair {
  planning::SurfaceMesh before, after;
  planning::TriangleBvh before_bvh, after_bvh;
  std::vector<Eigen::Vector3f> before_samples, after_samples;
};

const Pair& fire_station() {
  static const Pair pair = [] {
    Pair p;
    const std::string path = std::string(FLYCO_SOURCE_DIR) + "/tests/data/closed/fire_station.obj";
    if (const auto status = test::load_surface(path, p.before); !status.is_ok()) {
      std::fprintf(stderr, "%s\n", status.message().c_str());
      std::exit(1);
    }
    p.after = planning::test::nudged(p.before, 1);
    p.before_bvh.build(p.before);
    p.after_bvh.build(p.after);
    // The scan loop's sampling: its planning targets (0.35 m), thinned to 2000.
    planning::thin_samples(planning::sample_surface(p.before, 0.35F).points, 2000, p.before_samples);
    planning::thin_samples(planning::sample_surface(p.after, 0.35F).points, 2000, p.after_samples);
    return p;
  }();
  return pair;
}

void BM_SurfaceChange(benchmark::State& state) {
  const Pair& p = fire_station();
  float change = 0;
  for (auto _ : state) {
    change = planning::surface_change({&p.before_samples, &p.before_bvh}, {&p.after_samples, &p.after_bvh}, 5.0F);
    benchmark::DoNotOptimize(change);
  }
  state.counters["change_m"] = change;
}
BENCHMARK(BM_SurfaceChange)->Unit(benchmark::kMillisecond);

void BM_SampleChamferItReplaced(benchmark::State& state) {
  const Pair& p = fire_station();
  float change = 0;
  for (auto _ : state) {
    change = planning::chamfer_distance(p.before_samples, p.after_samples);
    benchmark::DoNotOptimize(change);
  }
  state.counters["change_m"] = change;
}
BENCHMARK(BM_SampleChamferItReplaced)->Unit(benchmark::kMillisecond);

// What the scan loop adds on top of the measure: the copy of the tree kept for the next one.
void BM_KeepTheTreeForTheNext(benchmark::State& state) {
  const Pair& p = fire_station();
  planning::TriangleBvh kept;
  for (auto _ : state) {
    kept = p.after_bvh;
    benchmark::DoNotOptimize(kept);
  }
}
BENCHMARK(BM_KeepTheTreeForTheNext)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
