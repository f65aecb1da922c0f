// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include "flyco/planning/atsp.hpp"

namespace flyco::planning {
namespace {

AtspProblem random_problem(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0, 100.0);
  AtspProblem p;
  p.n = n;
  p.cost.resize(n * n);
  for (double& c : p.cost) c = std::round(u(rng));
  return p;
}

// The optimum by trying every order (node 0 first for tours; `start` first for paths, and
// `end` last when there is one).
double brute_force(const AtspProblem& p) {
  std::vector<std::size_t> rest;
  const std::size_t first = p.start < 0 ? 0 : std::size_t(p.start);
  for (std::size_t i = 0; i < p.n; ++i)
    if (i != first) rest.push_back(i);
  double best = std::numeric_limits<double>::infinity();
  do {
    if (p.end >= 0 && rest.back() != std::size_t(p.end)) continue;
    std::vector<std::size_t> order{first};
    order.insert(order.end(), rest.begin(), rest.end());
    best = std::min(best, route_cost(p, order));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

bool is_permutation_of_all(const std::vector<std::size_t>& order, std::size_t n) {
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  return sorted == all;
}

TEST(Atsp, ExactForSmallToursAndPaths) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    AtspProblem p = random_problem(8, seed);
    AtspResult r;
    ASSERT_TRUE(solve_atsp(p, {}, r).is_ok());
    EXPECT_TRUE(r.exact);
    EXPECT_TRUE(is_permutation_of_all(r.order, p.n));
    EXPECT_DOUBLE_EQ(r.cost, brute_force(p));
    p.start = 3;  // open path from node 3, free end
    ASSERT_TRUE(solve_atsp(p, {}, r).is_ok());
    EXPECT_EQ(r.order.front(), 3U);
    EXPECT_DOUBLE_EQ(r.cost, brute_force(p));
  }
}

TEST(Atsp, LocalSearchMatchesTheOptimumOnSmallInstances) {
  AtspOptions search;
  search.exact_up_to = 0;  // force the local search
  // A fixed amount of work, not of time: the test also runs under sanitizers and qemu.
  search.max_kicks = 2000;
  search.time_limit = std::chrono::seconds(60);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    AtspProblem p = random_problem(9, seed);
    AtspResult r;
    ASSERT_TRUE(solve_atsp(p, search, r).is_ok());
    EXPECT_FALSE(r.exact);
    EXPECT_TRUE(is_permutation_of_all(r.order, p.n));
    EXPECT_DOUBLE_EQ(r.cost, brute_force(p)) << "seed " << seed;
    p.start = 0;
    ASSERT_TRUE(solve_atsp(p, search, r).is_ok());
    EXPECT_EQ(r.order.front(), 0U);
    EXPECT_DOUBLE_EQ(r.cost, brute_force(p)) << "open path, seed " << seed;
  }
}

TEST(Atsp, AnOpenPathWithAnEndFinishesThereAtTheOptimum) {
  // The global route's way home: a path from the drone that must end at the return's node.
  AtspOptions search;
  search.exact_up_to = 0;
  search.max_kicks = 2000;
  search.time_limit = std::chrono::seconds(60);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    AtspProblem p = random_problem(9, seed);
    p.start = 2;
    p.end = 7;
    AtspResult exact, local;
    ASSERT_TRUE(solve_atsp(p, {}, exact).is_ok());
    ASSERT_TRUE(solve_atsp(p, search, local).is_ok());
    for (const AtspResult* r : {&exact, &local}) {
      EXPECT_TRUE(is_permutation_of_all(r->order, p.n));
      EXPECT_EQ(r->order.front(), 2U);
      EXPECT_EQ(r->order.back(), 7U) << "seed " << seed;
      EXPECT_DOUBLE_EQ(r->cost, brute_force(p)) << "seed " << seed << (r == &exact ? " exact" : " local search");
    }
  }
  // From an initial route that ends elsewhere, and on a larger instance.
  AtspProblem p = random_problem(60, 4);
  p.start = 0;
  p.end = 1;
  p.initial.resize(60);
  std::iota(p.initial.begin(), p.initial.end(), 0);
  AtspOptions o;
  o.max_kicks = 100;
  AtspResult r;
  ASSERT_TRUE(solve_atsp(p, o, r).is_ok());
  EXPECT_EQ(r.order.front(), 0U);
  EXPECT_EQ(r.order.back(), 1U);
  // An end without a start, out of range, or the start itself is refused.
  AtspProblem bad = random_problem(5, 1);
  bad.end = 2;
  EXPECT_NE(solve_atsp(bad, {}, r).message().find("end node 2"), std::string::npos);
  bad.start = 0;
  bad.end = 5;
  EXPECT_FALSE(solve_atsp(bad, {}, r).is_ok());
  bad.end = 0;
  EXPECT_FALSE(solve_atsp(bad, {}, r).is_ok());
}

TEST(Atsp, LargerInstancesGiveValidToursBetterThanNearestNeighbour) {
  AtspProblem p = random_problem(120, 9);
  AtspOptions quick;
  quick.max_kicks = 0;  // local search from the nearest-neighbour tour only
  AtspOptions iterate;
  iterate.max_kicks = 200;
  iterate.time_limit = std::chrono::seconds(60);
  AtspResult local, iterated;
  ASSERT_TRUE(solve_atsp(p, quick, local).is_ok());
  ASSERT_TRUE(solve_atsp(p, iterate, iterated).is_ok());
  EXPECT_TRUE(is_permutation_of_all(iterated.order, p.n));
  EXPECT_DOUBLE_EQ(iterated.cost, route_cost(p, iterated.order));
  EXPECT_LE(iterated.cost, local.cost);
  EXPECT_GT(iterated.kicks, 0U);
}

TEST(Atsp, BadProblemsAreRefusedWithTheReason) {
  AtspResult r;
  EXPECT_FALSE(solve_atsp({}, {}, r).is_ok());
  AtspProblem p = random_problem(5, 1);
  p.cost.pop_back();
  EXPECT_NE(solve_atsp(p, {}, r).message().find("24 entries"), std::string::npos);
  p = random_problem(5, 1);
  p.cost[1 * 5 + 2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(solve_atsp(p, {}, r).message().find("from 1 to 2"), std::string::npos);
  p = random_problem(5, 1);
  p.start = 5;
  EXPECT_FALSE(solve_atsp(p, {}, r).is_ok());
  p.start = -1;
  p.cost[0] = std::numeric_limits<double>::quiet_NaN();  // the diagonal is ignored
  EXPECT_TRUE(solve_atsp(p, {}, r).is_ok());
  AtspProblem one;
  one.n = 1;
  one.cost = {0};
  ASSERT_TRUE(solve_atsp(one, {}, r).is_ok());
  EXPECT_EQ(r.order, std::vector<std::size_t>{0});
}

TEST(Atsp, AnInitialRouteIsOnlyImprovedAndABadOneRefused) {
  AtspProblem p = random_problem(40, 9);
  p.start = 3;
  // A poor start: the nodes in index order from 3.
  p.initial.push_back(3);
  for (std::size_t v = 0; v < 40; ++v)
    if (v != 3) p.initial.push_back(v);
  const double initial_cost = route_cost(p, p.initial);
  AtspOptions o;
  o.max_kicks = 50;
  AtspResult r;
  ASSERT_TRUE(solve_atsp(p, o, r).is_ok());
  EXPECT_EQ(r.order.front(), 3U);
  EXPECT_LT(r.cost, initial_cost);
  AtspProblem bad = p;
  bad.initial[5] = bad.initial[6];  // a node twice
  EXPECT_NE(solve_atsp(bad, o, r).message().find("initial route"), std::string::npos);
  bad = p;
  std::swap(bad.initial[0], bad.initial[1]);  // not from the start
  EXPECT_FALSE(solve_atsp(bad, o, r).is_ok());
}

}  // namespace
}  // namespace flyco::planning
