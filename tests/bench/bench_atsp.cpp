// SPDX-License-Identifier: Apache-2.0
// The ATSP solver on the TSPLIB instances in ../shared/data/tsplib (issue 5): gap to the
// published optimum and time, one core. Goals: mean gap <= 0.5%, worst <= 1%, <= 20 ms up to
// 171 nodes and <= 1 s up to 443. Each row solves the instance once per seed (five seeds) under
// the time limit of its size class; the counters give the mean and worst gap over the seeds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <map>

#include "tsplib.hpp"

namespace {

using namespace flyco;

const std::map<std::string, double> kOptimum = {{"br17", 39},     {"ftv33", 1286}, {"ftv35", 1473}, {"p43", 5620},
                                                {"ftv44", 1613},  {"ry48p", 14422}, {"ftv55", 1608}, {"ft70", 38673},
                                                {"ftv70", 1950},  {"ftv170", 2755}, {"rbg323", 1326}, {"rbg403", 2465}};

void BM_Atsp(benchmark::State& state, const std::string& name) {
  planning::AtspProblem problem;
  std::string error;
  if (!bench::read_tsplib_atsp(std::string(FLYCO_SOURCE_DIR) + "/../shared/data/tsplib/" + name + ".atsp", problem, error))
    return state.SkipWithError(error.c_str());
  planning::AtspOptions options;
  options.time_limit = problem.n <= 171 ? std::chrono::milliseconds(20) : std::chrono::milliseconds(1000);
  // FLYCO_ATSP_KICKS=N: N kicks whatever the time, to compare variants of the search on a
  // loaded machine by work done rather than by the clock.
  if (const char* k = std::getenv("FLYCO_ATSP_KICKS")) {
    options.max_kicks = std::strtoull(k, nullptr, 10);
    options.time_limit = std::chrono::seconds(60);
  }
  const double optimum = kOptimum.at(name);
  double gap_sum = 0, gap_max = 0;
  std::uint64_t seed = 0, kicks = 0;
  for (auto _ : state) {
    options.seed = ++seed;
    planning::AtspResult r;
    if (!planning::solve_atsp(problem, options, r)) return state.SkipWithError("solve failed");
    const double gap = (r.cost - optimum) / optimum;
    gap_sum += gap;
    gap_max = std::max(gap_max, gap);
    kicks += r.kicks;
  }
  state.counters["n"] = double(problem.n);
  state.counters["gap_mean_pct"] = 100 * gap_sum / double(seed);
  state.counters["gap_worst_pct"] = 100 * gap_max;
  state.counters["kicks"] = double(kicks) / double(seed);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"br17", "ftv33", "ftv35", "p43", "ftv44", "ry48p", "ftv55", "ft70", "ftv70", "ftv170", "rbg323", "rbg403"})
    benchmark::RegisterBenchmark(name, [name](benchmark::State& s) { BM_Atsp(s, name); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
}
