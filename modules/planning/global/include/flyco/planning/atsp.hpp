// SPDX-License-Identifier: Apache-2.0
#pragma once
// Asymmetric travelling salesman: the global planner's two route levels (group order from the
// drone, then the order inside each group; paper, "Consistency-aware Global Coverage Planning",
// solved there with LKH). Written here because LKH is research-only licensed and not packaged.
//
// Exact (Held-Karp dynamic programming) up to `exact_up_to` nodes. Above that, an iterated local
// search: a nearest-neighbour start, then orientation-preserving moves only (asymmetric costs
// make reversing a segment change its cost): Or-opt segment insertion (segments of 1 to 3
// nodes, forward) and the or-3opt segment exchange, both searched through candidate lists of
// each node's cheapest neighbours with don't-look bits; kicked by random double bridges (also
// orientation-preserving), keeping the best tour. Deterministic for a given seed.
//
// Open paths (fixed start, free end) are solved as tours through a dummy node that every node
// reaches for free and that only leads to the start.
#include <chrono>
#include <cstdint>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::planning {

struct AtspProblem {
  std::size_t n = 0;
  std::vector<double> cost;  // n x n, row-major: cost[i * n + j] from i to j; the diagonal is ignored
  // -1: a closed tour. Otherwise an open path that starts at this node and ends anywhere.
  long start = -1;
  // With a start: -1, the path ends anywhere; otherwise it ends at this node (not the start).
  long end = -1;
  // Optional: a route to start the local search from (every node once; an open path beginning
  // at `start`) instead of the nearest-neighbour one, so a good route can only get better.
  std::vector<std::size_t> initial;
};

struct AtspOptions {
  std::size_t exact_up_to = 12;  // nodes (an open path counts one more); at most 16
  std::size_t candidates = 10;  // neighbours per node in the candidate lists
  std::uint64_t seed = 1;
  // The search stops at whichever comes first.
  std::chrono::nanoseconds time_limit = std::chrono::milliseconds(20);
  std::size_t max_kicks = 100'000;
};

struct AtspResult {
  std::vector<std::size_t> order;  // the tour (starting at node 0) or the open path (at `start`)
  double cost = 0;                 // closed: including the return edge; open: without it
  bool exact = false;
  std::size_t kicks = 0;
};

// Errors: n = 0, a matrix of the wrong size, non-finite or negative off-diagonal costs, a start
// out of range, an initial route that is not a permutation (or does not begin at the start).
platform::Status solve_atsp(const AtspProblem& problem, const AtspOptions& options, AtspResult& out);

// Cost of a closed tour (with the return edge) or an open path (without).
double route_cost(const AtspProblem& problem, const std::vector<std::size_t>& order);

}  // namespace flyco::planning
