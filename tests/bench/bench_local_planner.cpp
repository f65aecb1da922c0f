// SPDX-License-Identifier: Apache-2.0
// The local trajectory optimisation (paper, Eq. 19) on random local paths through pillars:
// this project's L-BFGS with the Lewis-Overton line search against Debian's liblbfgs (its
// default More-Thuente search, and its backtracking weak-Wolfe search), on the same problems
// from the same start. Reports median and p99 time per solve, iterations, final cost relative
// to the best of the three, and how often each stops on a failure; and whether each allocates
// (liblbfgs mallocs its history on every call). Then whole local planning calls (horizon
// extraction + A* + optimisation + the hard-limit check) on routes through a wall with a door and
// a row of pillars, the per-call figure. Last, whole planning calls in the clearance grid
// of a simulated scene (the local flight HIL test's fire station with trees on the route's
// legs), from random states along that route, through the runtime's own map adapter.
//
//   ./build/host-release/tests/bench/bench_local_planner [problems, default 200]
#include <lbfgs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "flyco/planning/lbfgs.hpp"
#include "flyco/planning/clearance_grid_map.hpp"
#include "flyco/planning/local_planner.hpp"
#include "flyco/planning/trajectory_cost.hpp"
#include "flyco/platform/clock.hpp"
#include "orchard_scene.hpp"

namespace {

using namespace flyco::planning;

class Pillars final : public ClearanceField {
 public:
  std::vector<Eigen::Vector2d> centres;
  double radius = 0.3;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    double best = 1e9;
    gradient = Eigen::Vector3d::UnitX();
    for (const auto& c : centres) {
      const Eigen::Vector2d d = p.head<2>() - c;
      const double r = d.norm();
      if (r - radius < best) {
        best = r - radius;
        gradient = r > 1e-9 ? Eigen::Vector3d(d.x() / r, d.y() / r, 0) : Eigen::Vector3d::UnitX();
      }
    }
    return best;
  }
};

// A 10 m horizon: a waypoint every ~1.2 m, every third a viewpoint, pillars beside the line.
void random_problem(std::mt19937& rng, Pillars& field, TrajectoryCost& cost) {
  std::uniform_real_distribution<double> u(-1, 1);
  MincoSnap::BoundaryState head = MincoSnap::BoundaryState::Zero(), tail = MincoSnap::BoundaryState::Zero();
  head.row(0) << 0, 0, 3, -0.3, 0;
  head.row(1) << 0.6 * u(rng), 0.3 * u(rng), 0, 0, 0;
  std::vector<LocalPathPoint> path(8);
  std::vector<double> durations(path.size());
  field.centres.clear();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double x = 1.25 * double(i + 1);
    path[i].q << x, 0.6 * u(rng), 3 + 0.4 * u(rng), -0.3 + 0.3 * u(rng), 0.5 * u(rng);
    path[i].fixed = i % 3 == 1;
    durations[i] = 1.25 / 0.8;
    field.centres.emplace_back(x + 0.6, (u(rng) > 0 ? 1.0 : -1.0) * (1.0 + 0.3 * u(rng)));
  }
  TrajectoryLimits limits;
  limits.max_speed *= 0.95;
  cost.setup(head, tail, path, durations, &field, limits, TrajectoryWeights{});
}

struct Row {
  const char* name;
  std::vector<double> ms, iterations, cost;
  int failures = 0;
};

lbfgsfloatval_t evaluate_c(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, const int n, const lbfgsfloatval_t) {
  auto* cost = static_cast<TrajectoryCost*>(instance);
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::Map<Eigen::VectorXd> gv(g, n);
  return cost->evaluate(xv, gv);
}

// Pillars and a wall with a door, answering both of the local planner's questions.
class Clutter final : public LocalPlannerMap {
 public:
  std::vector<Eigen::Vector2d> pillars;
  float clearance(const Eigen::Vector3f& p) const override {
    Eigen::Vector3d g;
    return float(distance(p.cast<double>(), g));
  }
  bool known(const Eigen::Vector3f&) const override { return true; }
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    double best = 10;
    gradient = Eigen::Vector3d::UnitZ();
    for (const auto& c : pillars) {
      const Eigen::Vector2d d = p.head<2>() - c;
      const double r = d.norm() - 0.3;
      if (r < best) {
        best = r;
        gradient << d.normalized(), 0;
      }
    }
    // The wall x in [4.5, 4.9] with a door y in [1, 3], z in [1, 3], as four boxes.
    const Eigen::Vector3d lo[4] = {{4.5, -20, -1}, {4.5, 3, -1}, {4.5, 1, -1}, {4.5, 1, 3}};
    const Eigen::Vector3d hi[4] = {{4.9, 1, 20}, {4.9, 20, 20}, {4.9, 3, 1}, {4.9, 3, 20}};
    for (int b = 0; b < 4; ++b) {
      const Eigen::Vector3d nearest = p.cwiseMax(lo[b]).cwiseMin(hi[b]);
      const double r = (p - nearest).norm();
      if (r < best) {
        best = r;
        gradient = r > 1e-9 ? Eigen::Vector3d((p - nearest) / r) : Eigen::Vector3d::UnitZ();
      }
    }
    return best;
  }
};

// The orchard's clearance grid from the scene's true surfaces (ground included), over the whole
// route at once: 52 x 36 x 8 m at 0.2 m.
bool orchard_grid(flyco::topics::ClearanceGrid& grid) {
  flyco::hal::sim::World world;
  if (!flyco::test::build_orchard(world, std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default")) return false;
  grid.place({20, -7, 4});
  const Eigen::Vector3i& n = grid.size();
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y)
      for (int x = 0; x < n.x(); ++x) {
        const Eigen::Vector3f c = grid.cell_centre(x, y, z);
        grid.set(x, y, z, float(world.clearance({c.x(), c.y(), c.z()}, 1.5, true)), true);
      }
  return true;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  const int problems = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
  Row ours{"ours (Lewis-Overton)", {}, {}, {}}, mt{"liblbfgs More-Thuente", {}, {}, {}},
      bt{"liblbfgs backtracking Wolfe", {}, {}, {}};
  std::mt19937 rng(11);
  Pillars field;
  TrajectoryCost cost;
  Lbfgs solver(64);
  for (int p = 0; p < problems; ++p) {
    random_problem(rng, field, cost);
    const auto n = Eigen::Index(cost.variables());
    Eigen::VectorXd x0(n), x(n), g(n);
    cost.initial(x0);
    double best = 1e300;
    double results[3] = {0, 0, 0};
    {
      x = x0;
      const auto t0 = flyco::platform::cpu_stopwatch_now();
      const LbfgsResult r = solver.minimise(cost, x);
      ours.ms.push_back(double((flyco::platform::cpu_stopwatch_now() - t0).count()) * 1e-6);
      ours.iterations.push_back(double(r.iterations));
      if (r.stop == LbfgsStop::kLineSearchFailed || r.stop == LbfgsStop::kNotFinite) ++ours.failures;
      results[0] = r.cost;
    }
    for (int which = 0; which < 2; ++which) {
      Row& row = which == 0 ? mt : bt;
      lbfgs_parameter_t param;
      lbfgs_parameter_init(&param);
      param.max_iterations = 100;
      param.epsilon = 1e-5;
      param.linesearch = which == 0 ? LBFGS_LINESEARCH_MORETHUENTE : LBFGS_LINESEARCH_BACKTRACKING_WOLFE;
      x = x0;
      lbfgsfloatval_t fx = 0;
      int iterations = 0;
      // liblbfgs takes C callbacks and one user pointer.
      struct Ctx {
        TrajectoryCost* cost;
        int* iterations;
      } ctx{&cost, &iterations};
      auto eval = [](void* c, const lbfgsfloatval_t* xx, lbfgsfloatval_t* gg, const int nn, const lbfgsfloatval_t step) {
        return evaluate_c(static_cast<Ctx*>(c)->cost, xx, gg, nn, step);
      };
      auto prog = [](void* c, const lbfgsfloatval_t*, const lbfgsfloatval_t*, const lbfgsfloatval_t, const lbfgsfloatval_t,
                     const lbfgsfloatval_t, const lbfgsfloatval_t, int, int k, int) -> int {
        *static_cast<Ctx*>(c)->iterations = k;
        return 0;
      };
      const auto t0 = flyco::platform::cpu_stopwatch_now();
      const int status = lbfgs(int(n), x.data(), &fx, eval, prog, &ctx, &param);
      row.ms.push_back(double((flyco::platform::cpu_stopwatch_now() - t0).count()) * 1e-6);
      row.iterations.push_back(double(iterations));
      // Converged, stopped by the delta test, or already minimal count as success.
      if (status < 0 && status != LBFGSERR_MAXIMUMITERATION) ++row.failures;
      results[1 + which] = cost.evaluate(x, g);
    }
    for (double r : results) best = std::min(best, r);
    ours.cost.push_back(results[0] / best);
    mt.cost.push_back(results[1] / best);
    bt.cost.push_back(results[2] / best);
  }
  std::printf("%d problems (8-point horizon, 3 viewpoints fixed, 45 variables), one core\n", problems);
  std::printf("  %-30s %10s %10s %11s %12s %12s %9s %s\n", "solver", "median ms", "p99 ms", "median its",
              "cost/best md", "cost/best p99", "failures", "allocates per call");
  for (const Row* r : {&ours, &mt, &bt})
    std::printf("  %-30s %10.2f %10.2f %11.0f %12.3f %12.3f %9d %s\n", r->name, percentile(r->ms, 0.5), percentile(r->ms, 0.99),
                percentile(r->iterations, 0.5), percentile(r->cost, 0.5), percentile(r->cost, 0.99), r->failures,
                r == &ours ? "no" : "yes (its history, every call)");

  // Whole local planning calls.
  std::vector<double> call_ms, its;
  int failed = 0;
  LocalPlanner planner;
  Clutter clutter;
  std::uniform_real_distribution<double> u(-1, 1);
  for (int p = 0; p < problems; ++p) {
    clutter.pillars.assign({{1.5 + 0.3 * u(rng), -1.5 + 0.3 * u(rng)}, {7.0 + 0.3 * u(rng), 0.0 + 0.3 * u(rng)}});
    flyco::planning::GlobalPath path;
    path.points[path.count++] = {float(2.5 + 0.3 * u(rng)), float(0.3 * u(rng)), float(2 + 0.3 * u(rng)), -0.2F, float(0.4 * u(rng)), 0};
    path.points[path.count++] = {float(6.0 + 0.3 * u(rng)), float(2.0 + 0.3 * u(rng)), 2.0F, -0.3F, float(0.4 * u(rng)), 1};
    path.points[path.count++] = {float(8.5 + 0.3 * u(rng)), float(1.5 + 0.5 * u(rng)), float(2.2 + 0.3 * u(rng)), -0.1F, float(0.4 * u(rng)), 2};
    LocalState s;
    s.position = {0, 0, 2};
    s.velocity = {0.4 * (1 + u(rng)), 0.1 * u(rng), 0};  // within the 1 m/s limit
    const auto t0 = flyco::platform::cpu_stopwatch_now();
    const auto status = planner.plan(s, path, 0, clutter);
    call_ms.push_back(double((flyco::platform::cpu_stopwatch_now() - t0).count()) * 1e-6);
    its.push_back(double(planner.stats().optimiser.iterations));
    if (!status.is_ok()) {
      if (failed < 6) std::printf("  refused: %s\n", status.message().c_str());
      ++failed;
    }
  }
  std::printf("\nwhole local planning calls (horizon + A* through a door + optimisation + check), %d routes:\n", problems);
  std::printf("  median %.2f ms, p99 %.2f ms, median iterations %.0f, refused by the hard-limit check or search: %d\n",
              percentile(call_ms, 0.5), percentile(call_ms, 0.99), percentile(its, 0.5), failed);

  // Whole planning calls in the simulated orchard's clearance grid.
  flyco::topics::ClearanceGrid grid({.resolution = 0.2F, .size_cells = {260, 180, 40}});
  if (!orchard_grid(grid)) {
    std::printf("orchard scene not found\n");
    return 1;
  }
  ClearanceGridMap orchard;
  orchard.use(&grid);
  const flyco::planning::GlobalPath route = flyco::test::route_round_the_station();
  std::vector<double> orchard_ms, orchard_its, orchard_cost;
  int orchard_failed = 0, sampled = 0;
  // The same states planned with long legs left whole (one piece per leg, the planner before
  // max_piece_length): the cost of the extra pieces, measured in this run.
  flyco::planning::LocalPlannerConfig unsplit_config;
  unsplit_config.max_piece_length = 0;
  LocalPlanner unsplit(unsplit_config);
  std::vector<double> unsplit_ms;
  int unsplit_failed = 0;
  std::uint32_t reoptimised = 0, stretched = 0;
  while (sampled < problems) {
    // A random point on a random leg (the take-off point to the first viewpoint included),
    // moving along it at up to 0.9 m/s.
    const std::size_t leg = std::size_t(double(route.count) * 0.5 * (1 + u(rng))) % route.count;
    const Eigen::Vector3d to(route.points[leg].x, route.points[leg].y, route.points[leg].z);
    const Eigen::Vector3d from = leg == 0 ? Eigen::Vector3d(0, 0, 3)
                                          : Eigen::Vector3d(route.points[leg - 1].x, route.points[leg - 1].y, route.points[leg - 1].z);
    LocalState s;
    s.position = from + 0.5 * (1 + u(rng)) * (to - from) + Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng));
    Eigen::Vector3d unused;
    if (orchard.distance(s.position, unused) < 0.8) continue;  // the drone would not be there
    s.velocity = 0.45 * (1 + u(rng)) * (to - from).normalized();
    s.yaw = leg == 0 ? 0.0 : route.points[leg - 1].yaw;
    s.pitch = -0.15;
    ++sampled;
    const auto t0 = flyco::platform::cpu_stopwatch_now();
    const auto status = planner.plan(s, route, leg, orchard);
    orchard_ms.push_back(double((flyco::platform::cpu_stopwatch_now() - t0).count()) * 1e-6);
    orchard_its.push_back(double(planner.stats().optimiser.iterations));
    orchard_cost.push_back(planner.stats().optimiser.cost);
    reoptimised += planner.stats().reoptimised;
    stretched += planner.stats().stretches;
    const auto t1 = flyco::platform::cpu_stopwatch_now();
    unsplit_failed += unsplit.plan(s, route, leg, orchard).is_ok() ? 0 : 1;
    unsplit_ms.push_back(double((flyco::platform::cpu_stopwatch_now() - t1).count()) * 1e-6);
    if (!status.is_ok()) {
      if (orchard_failed < 6) std::printf("  refused: %s\n", status.message().c_str());
      ++orchard_failed;
    }
  }
  std::printf("\nwhole local planning calls in the simulated orchard's clearance grid (fire station, three pines on the route's legs), "
              "%d random states along the route:\n", problems);
  std::printf("  median %.2f ms, p99 %.2f ms, median iterations %.0f (p99 %.0f), median final cost %.1f; re-optimised %u, "
              "time-stretched %u; refused: %d\n",
              percentile(orchard_ms, 0.5), percentile(orchard_ms, 0.99), percentile(orchard_its, 0.5), percentile(orchard_its, 0.99),
              percentile(orchard_cost, 0.5), reoptimised, stretched, orchard_failed);
  std::printf("  the same states with long legs unsplit (max_piece_length 0): median %.2f ms, p99 %.2f ms, refused: %d; split / unsplit "
              "median %.2fx\n",
              percentile(unsplit_ms, 0.5), percentile(unsplit_ms, 0.99), unsplit_failed, percentile(orchard_ms, 0.5) / percentile(unsplit_ms, 0.5));
  return 0;
}
