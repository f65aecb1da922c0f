// SPDX-License-Identifier: Apache-2.0
// The onboard request build (prediction thread, 1 Hz) on a building-sized target map: the
// whole build, and the part of it that leaves detached stray parts out before farthest-point
// sampling (keep_main_parts over the 16384-point pool), and the farthest-point sampling itself
// (2048 of the pool's 16384 points) against the point-by-point scan it replaced.
//
//   ./build/host-release/tests/bench/bench_request_builder
#include <benchmark/benchmark.h>

#include <random>

#include "farthest_point_reference.hpp"
#include "flyco/geometry/farthest_point_sampling.hpp"
#include "flyco/geometry/main_parts.hpp"
#include "flyco/prediction/request_builder.hpp"

namespace {

using namespace flyco;

// A 21 x 11 x 11 m box's walls and roof at a 0.1 m voxel pitch, as the target map holds a
// fire station (about 100k voxels), plus a tree's worth of stray voxels 15 m off.
std::vector<Eigen::Vector3f> building_map() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3f size(21, 11, 11);
  for (int i = 0; i < 100000; ++i) {
    Eigen::Vector3f p(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z());
    const int face = i % 5;  // four walls and the roof
    if (face < 4) p[face % 2] = (face < 2) ? 0.0F : size[face % 2];
    else p.z() = size.z();
    out.push_back(p);
  }
  for (int i = 0; i < 40; ++i) out.push_back(Eigen::Vector3f(-15.0F + u(rng), 20.0F + u(rng), 3.0F + 2 * u(rng)));
  return out;
}

void BM_RequestBuild(benchmark::State& state) {
  const auto map = building_map();
  prediction::RequestBuilder builder;
  prediction::PredictionRequest request;
  for (auto _ : state) {
    if (!builder.build({map, {}, {}, 0.0, nullptr, {}, 1, 0}, request).is_ok()) state.SkipWithError("build failed");
    benchmark::DoNotOptimize(request.points.data());
  }
}
BENCHMARK(BM_RequestBuild)->Unit(benchmark::kMillisecond);

void BM_KeepMainPartsOfThePool(benchmark::State& state) {
  auto map = building_map();
  std::shuffle(map.begin(), map.end(), std::mt19937(5));
  map.resize(prediction::RequestBuilderConfig{}.fps_pool);
  std::vector<std::uint32_t> keep;
  for (auto _ : state) {
    geometry::keep_main_parts(map, 2.0F, 0.05, keep);
    benchmark::DoNotOptimize(keep.data());
  }
}
BENCHMARK(BM_KeepMainPartsOfThePool)->Unit(benchmark::kMillisecond);

// The request's sampling: 2048 of a 16384-point pool of the building's map.
std::vector<Eigen::Vector3f> sampling_pool() {
  std::vector<Eigen::Vector3f> pool = building_map();
  pool.resize(16384);
  return pool;
}

void BM_FarthestPointSample(benchmark::State& state) {
  const std::vector<Eigen::Vector3f> pool = sampling_pool();
  std::vector<std::size_t> chosen;
  std::vector<float> scratch;
  for (auto _ : state) {
    geometry::farthest_point_sample(pool, 2048, chosen, scratch);
    benchmark::DoNotOptimize(chosen.data());
  }
}
BENCHMARK(BM_FarthestPointSample)->Unit(benchmark::kMillisecond);

void BM_FarthestPointSamplePointByPoint(benchmark::State& state) {
  const std::vector<Eigen::Vector3f> pool = sampling_pool();
  for (auto _ : state) benchmark::DoNotOptimize(test::farthest_point_reference(pool, 2048).data());
}
BENCHMARK(BM_FarthestPointSamplePointByPoint)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
