// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/atsp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

namespace flyco::planning {
namespace {

constexpr double kEps = 1e-9;
constexpr std::size_t kMaxOrOptSegment = 3;
// The walk may go on from a tour up to this much above the best (tried: 0.3%, and half a mean
// edge length; both no better than accepting only better or equal tours).
constexpr double kWorseAccepted = 1.01;

// A closed-tour instance of m nodes (the open path's dummy node included).
struct Instance {
  std::size_t m = 0;
  std::vector<double> c;
  double at(std::size_t i, std::size_t j) const { return c[i * m + j]; }
};

Instance closed_instance(const AtspProblem& p) {
  Instance inst;
  if (p.start < 0) {
    inst.m = p.n;
    inst.c = p.cost;
    return inst;
  }
  // Open path from `start`: node n is a dummy reached from anywhere for free (from `end` only,
  // when there is one) that leads only to the start, so a tour ... last -> dummy -> start ...
  // is the path start ... last.
  double total = 0;
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = 0; j < p.n; ++j)
      if (i != j) total += p.cost[i * p.n + j];
  const double forbidden = 2 * total + 1;  // dearer than any tour that avoids it
  inst.m = p.n + 1;
  inst.c.assign(inst.m * inst.m, 0.0);
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = 0; j < p.n; ++j) inst.c[i * inst.m + j] = p.cost[i * p.n + j];
  for (std::size_t j = 0; j < p.n; ++j) inst.c[p.n * inst.m + j] = std::size_t(p.start) == j ? 0.0 : forbidden;
  if (p.end >= 0)
    for (std::size_t i = 0; i < p.n; ++i) inst.c[i * inst.m + p.n] = std::size_t(p.end) == i ? 0.0 : forbidden;
  return inst;
}

double tour_cost(const Instance& inst, const std::vector<std::size_t>& tour) {
  double s = 0;
  for (std::size_t i = 0; i < tour.size(); ++i) s += inst.at(tour[i], tour[(i + 1) % tour.size()]);
  return s;
}

// Held-Karp over subsets containing node 0.
std::vector<std::size_t> held_karp(const Instance& inst) {
  const std::size_t m = inst.m;
  if (m <= 2) {
    std::vector<std::size_t> t(m);
    std::iota(t.begin(), t.end(), 0);
    return t;
  }
  const std::size_t k = m - 1;  // nodes 1..m-1 as bits 0..k-1
  const std::size_t subsets = std::size_t{1} << k;
  std::vector<double> dp(subsets * k, std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> parent(subsets * k, 0);
  for (std::size_t j = 0; j < k; ++j) dp[(std::size_t{1} << j) * k + j] = inst.at(0, j + 1);
  for (std::size_t s = 1; s < subsets; ++s)
    for (std::size_t j = 0; j < k; ++j) {
      if (!(s >> j & 1)) continue;
      const double here = dp[s * k + j];
      if (!std::isfinite(here)) continue;
      for (std::size_t nx = 0; nx < k; ++nx) {
        if (s >> nx & 1) continue;
        const std::size_t t = s | (std::size_t{1} << nx);
        const double v = here + inst.at(j + 1, nx + 1);
        if (v < dp[t * k + nx]) {
          dp[t * k + nx] = v;
          parent[t * k + nx] = std::uint8_t(j);
        }
      }
    }
  const std::size_t full = subsets - 1;
  std::size_t last = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < k; ++j) {
    const double v = dp[full * k + j] + inst.at(j + 1, 0);
    if (v < best) {
      best = v;
      last = j;
    }
  }
  std::vector<std::size_t> tour(m);
  std::size_t s = full, j = last;
  for (std::size_t i = m - 1; i >= 1; --i) {
    tour[i] = j + 1;
    const std::size_t pj = parent[s * k + j];
    s &= ~(std::size_t{1} << j);
    j = pj;
  }
  tour[0] = 0;
  return tour;
}

// The iterated local search over one closed instance.
class LocalSearch {
 public:
  LocalSearch(const Instance& inst, const AtspOptions& options)
      : inst_(inst), m_(inst.m), rng_(options.seed), pos_(inst.m), active_(inst.m, 0) {
    // Candidate lists: each node's cheapest successors, and its cheapest predecessors.
    const std::size_t k = std::min(options.candidates, m_ - 1);
    out_.resize(m_);
    in_.resize(m_);
    std::vector<std::size_t> order;
    // The k other nodes u with the smallest cost(u), cheapest first.
    auto cheapest = [&](std::size_t v, auto&& cost) {
      order.resize(m_);
      std::iota(order.begin(), order.end(), 0);
      order.erase(order.begin() + long(v));
      std::partial_sort(order.begin(), order.begin() + long(k), order.end(),
                        [&](std::size_t a, std::size_t b) { return cost(a) < cost(b); });
      return std::vector<std::size_t>(order.begin(), order.begin() + long(k));
    };
    for (std::size_t v = 0; v < m_; ++v) {
      out_[v] = cheapest(v, [&](std::size_t u) { return inst_.at(v, u); });
      in_[v] = cheapest(v, [&](std::size_t u) { return inst_.at(u, v); });
    }
  }

  void set_tour(std::vector<std::size_t> tour) {
    tour_ = std::move(tour);
    reindex();
  }
  const std::vector<std::size_t>& tour() const { return tour_; }

  // Nearest neighbour from node 0.
  void nearest_neighbour() {
    std::vector<std::uint8_t> used(m_, 0);
    std::vector<std::size_t> t{0};
    used[0] = 1;
    for (std::size_t step = 1; step < m_; ++step) {
      const std::size_t v = t.back();
      std::size_t best = m_;
      for (std::size_t u = 0; u < m_; ++u)
        if (!used[u] && (best == m_ || inst_.at(v, u) < inst_.at(v, best))) best = u;
      used[best] = 1;
      t.push_back(best);
    }
    set_tour(std::move(t));
  }

  // Local search to a local optimum, from the nodes marked active.
  void optimise() {
    while (!queue_.empty()) {
      const std::size_t v = queue_.back();
      queue_.pop_back();
      active_[v] = 0;
      improve_from(v);  // an applied move re-activates its endpoints, v among them
    }
  }
  void activate_all() {
    queue_.clear();
    for (std::size_t v = 0; v < m_; ++v) activate(v);
  }

  // A random segment exchange (the orientation-preserving double bridge) of short segments near
  // a random place. (Tried: one kick in ten with segments up to a third of the tour; worse.)
  void kick() {
    if (m_ < 8) return;
    const std::size_t span = std::max<std::size_t>(1, std::min<std::size_t>(50, m_ / 3));
    std::uniform_int_distribution<std::size_t> start(0, m_ - 1), len(1, span);
    const std::size_t i = start(rng_), a = len(rng_), b = len(rng_);
    if (a + b + 1 >= m_) return;
    // t1 = tour[i], segments [i+1, i+a] and [i+a+1, i+a+b], then t6.
    exchange(i, i + 1, i + a, i + a + 1, i + a + b);
  }

  double cost() const { return tour_cost(inst_, tour_); }

 private:
  std::size_t at(std::size_t i) const { return tour_[i % m_]; }
  std::size_t succ(std::size_t v) const { return tour_[(pos_[v] + 1) % m_]; }
  std::size_t pred(std::size_t v) const { return tour_[(pos_[v] + m_ - 1) % m_]; }
  // Tour positions after `from` (0 = from itself).
  std::size_t offset(std::size_t from, std::size_t v) const { return (pos_[v] + m_ - pos_[from]) % m_; }
  void reindex() {
    for (std::size_t i = 0; i < m_; ++i) pos_[tour_[i]] = i;
  }
  // Don't-look bits: a node is searched again only once an edge at it changed.
  void activate(std::size_t v) {
    if (!active_[v]) {
      active_[v] = 1;
      queue_.push_back(v);
    }
  }

  // Tour ... t1 | [p2 .. p3] [p4 .. p5] | t6 ... (positions, any may exceed m: taken mod m)
  // becomes ... t1 [p4 .. p5] [p2 .. p3] t6 ...; the endpoints are activated.
  void exchange(std::size_t p1, std::size_t p2, std::size_t p3, std::size_t p4, std::size_t p5) {
    scratch_.clear();
    for (std::size_t p = p4; p <= p5; ++p) scratch_.push_back(at(p));
    for (std::size_t p = p2; p <= p3; ++p) scratch_.push_back(at(p));
    for (std::size_t p = p5 + 1; p < p1 + m_; ++p) scratch_.push_back(at(p));
    scratch_.push_back(at(p1));
    for (std::size_t v : {at(p1), at(p2), at(p3), at(p4), at(p5), at(p5 + 1)}) activate(v);
    tour_.swap(scratch_);
    reindex();
  }

  // Or-opt: move the segment of 1..3 nodes starting at v forward-oriented between a and succ(a).
  // Or-3opt: exchange [succ(t1) .. t3] and [t4 .. t5] with t1 = v, through candidate lists.
  bool improve_from(std::size_t v) {
    // Or-opt, segments starting at v.
    for (std::size_t len = 1; len <= kMaxOrOptSegment && len + 2 < m_; ++len) {
      const std::size_t s1 = v, sl = at(pos_[v] + len - 1), p = pred(s1), q = succ(sl);
      const double removed = inst_.at(p, s1) + inst_.at(sl, q) - inst_.at(p, q);
      if (removed <= kEps) continue;
      for (std::size_t a : in_[s1]) {
        const std::size_t off = offset(s1, a);
        if (off < len || a == p) continue;  // a inside the segment, or where it is already
        const std::size_t b = succ(a);
        const double added = inst_.at(a, s1) + inst_.at(sl, b) - inst_.at(a, b);
        if (added < removed - kEps) {
          // Moving [s1..sl] after a is exchanging it with [q .. a].
          const std::size_t ps = pos_[s1];
          exchange(ps + m_ - 1, ps, ps + len - 1, ps + len, ps + off);
          return true;
        }
      }
      for (std::size_t b : out_[sl]) {
        const std::size_t off = offset(s1, b);
        if (off < len || b == q) continue;
        const std::size_t a = pred(b);
        if (a == sl) continue;
        const double added = inst_.at(a, s1) + inst_.at(sl, b) - inst_.at(a, b);
        if (added < removed - kEps) {
          const std::size_t ps = pos_[s1];
          const std::size_t off_a = offset(s1, a);
          exchange(ps + m_ - 1, ps, ps + len - 1, ps + len, ps + off_a);
          return true;
        }
      }
    }
    // Or-3opt from v's outgoing edge. (Tried: from its incoming edge as well; each search
    // costs twice as much and, for a fixed time, fewer kicks gave worse tours.)
    return or3opt(v);
  }

  // Or-3opt: t2 = succ(t1), t4 from t1's candidates, t3 = pred(t4), t5 from t2's in-candidates
  // between t4 and t1, t6 = succ(t5).
  bool or3opt(std::size_t t1) {
    const std::size_t t2 = succ(t1);
    const double c12 = inst_.at(t1, t2);
    for (std::size_t t4 : out_[t1]) {
      const double g1 = c12 - inst_.at(t1, t4);
      if (g1 <= kEps) break;  // candidates are sorted: no later one gains either
      const std::size_t o4 = offset(t1, t4);
      if (o4 < 2) continue;
      const std::size_t t3 = pred(t4);
      const double g2 = g1 + inst_.at(t3, t4);
      for (std::size_t t5 : in_[t2]) {
        const std::size_t o5 = offset(t1, t5);
        if (o5 < o4) continue;  // t5 must lie in [t4 .. pred(t1)]
        const std::size_t t6 = succ(t5);
        const double gain = g2 - inst_.at(t5, t2) + inst_.at(t5, t6) - inst_.at(t3, t6);
        if (gain > kEps) {
          const std::size_t p1 = pos_[t1];
          exchange(p1, p1 + 1, p1 + o4 - 1, p1 + o4, p1 + o5);
          return true;
        }
      }
    }
    return false;
  }

  const Instance& inst_;
  std::size_t m_;
  std::mt19937_64 rng_;
  std::vector<std::size_t> tour_, pos_, scratch_, queue_;
  std::vector<std::uint8_t> active_;
  std::vector<std::vector<std::size_t>> out_, in_;
};

// The route from the closed tour: rotated to node 0, or, for an open path, cut at the dummy.
std::vector<std::size_t> route_of(const AtspProblem& p, const std::vector<std::size_t>& tour) {
  std::vector<std::size_t> r;
  const std::size_t m = tour.size();
  const std::size_t first = p.start < 0 ? 0 : std::size_t(p.start);
  const std::size_t i0 = std::size_t(std::find(tour.begin(), tour.end(), first) - tour.begin());
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t v = tour[(i0 + k) % m];
    if (v < p.n) r.push_back(v);
  }
  return r;
}

}  // namespace

double route_cost(const AtspProblem& p, const std::vector<std::size_t>& order) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < order.size(); ++i) s += p.cost[order[i] * p.n + order[i + 1]];
  if (p.start < 0 && order.size() > 1) s += p.cost[order.back() * p.n + order.front()];
  return s;
}

platform::Status solve_atsp(const AtspProblem& p, const AtspOptions& options, AtspResult& out) {
  out = {};
  if (p.n == 0) return platform::Status::error("atsp: no nodes");
  if (p.cost.size() != p.n * p.n)
    return platform::Status::error("atsp: cost matrix has " + std::to_string(p.cost.size()) + " entries, expected " +
                                   std::to_string(p.n * p.n));
  if (p.start >= long(p.n)) return platform::Status::error("atsp: start node " + std::to_string(p.start) + " out of range");
  if (p.end >= 0 && (p.start < 0 || p.end >= long(p.n) || (p.end == p.start && p.n > 1)))
    return platform::Status::error("atsp: end node " + std::to_string(p.end) + " needs a start, in range and not the start");
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = 0; j < p.n; ++j)
      if (i != j && !(std::isfinite(p.cost[i * p.n + j]) && p.cost[i * p.n + j] >= 0))
        return platform::Status::error("atsp: cost from " + std::to_string(i) + " to " + std::to_string(j) +
                                       " is negative or not finite");
  if (!p.initial.empty()) {
    std::vector<std::uint8_t> seen(p.n, 0);
    bool valid = p.initial.size() == p.n && (p.start < 0 || p.initial.front() == std::size_t(p.start));
    for (std::size_t v : p.initial) {
      if (!valid) break;
      valid = v < p.n && seen[v] == 0;
      if (valid) seen[v] = 1;
    }
    if (!valid) return platform::Status::error("atsp: the initial route is not every node once from the start");
  }
  const Instance inst = closed_instance(p);
  std::vector<std::size_t> best;
  // Held-Karp's table is 2^(m-1) x (m-1): capped at 16 nodes (~8 MB).
  if (inst.m <= std::clamp<std::size_t>(options.exact_up_to, 3, 16)) {
    best = held_karp(inst);
    out.exact = true;
  } else {
    const auto deadline = std::chrono::steady_clock::now() + options.time_limit;
    LocalSearch search(inst, options);
    if (p.initial.empty()) {
      search.nearest_neighbour();
    } else {
      std::vector<std::size_t> tour = p.initial;
      if (p.start >= 0) tour.push_back(p.n);  // the open path's dummy closes it
      search.set_tour(std::move(tour));
    }
    search.activate_all();
    search.optimise();
    best = search.tour();
    double best_cost = search.cost();
    // The walk goes on from `current`, which is the best tour except now and then a slightly
    // worse one (within 1% of the best, one time in twenty): pure "better or equal" acceptance
    // stays in one funnel for good (ftv55 and ftv170 reached 2.2% and 1.2% above the optimum).
    std::vector<std::size_t> current = best;
    double current_cost = best_cost;
    std::mt19937_64 accept_rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
    std::uniform_int_distribution<int> one_in_twenty(0, 19);
    for (; out.kicks < options.max_kicks && std::chrono::steady_clock::now() < deadline; ++out.kicks) {
      search.kick();
      search.optimise();
      const double c = search.cost();
      if (c <= current_cost + kEps || (c < best_cost * kWorseAccepted && one_in_twenty(accept_rng) == 0)) {
        current = search.tour();
        current_cost = c;
        if (c <= best_cost + kEps) {  // equal too: lets the search walk plateaus
          best_cost = std::min(best_cost, c);
          best = current;
        }
      } else {
        search.set_tour(current);
      }
    }
  }
  out.order = route_of(p, best);
  out.cost = route_cost(p, out.order);
  return platform::Status::ok();
}

}  // namespace flyco::planning
