// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/route_planning.hpp"

#include "route_roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <string>

namespace flyco::planning {
namespace {

constexpr std::size_t kSkeletonNeighbours = 8;
constexpr double kInf = std::numeric_limits<double>::infinity();

float wrapped_angle(float a) { return std::remainder(a, 2.0F * float(M_PI)); }

Eigen::Vector3f centroid_of(const std::vector<Viewpoint>& vps, const std::vector<std::uint32_t>& members) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (std::uint32_t m : members) c += vps[m].position;
  return members.empty() ? c : Eigen::Vector3f(c / float(members.size()));
}

std::size_t nearest_seed(const Eigen::Vector3f& p, const std::vector<Eigen::Vector3f>& seeds) {
  std::size_t best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    const float d = (seeds[s] - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = s;
    }
  }
  return best;
}

// Lloyd's k-means from `seeds`; returns the non-empty groups.
std::vector<ViewpointGroup> lloyd(const std::vector<Viewpoint>& vps, const std::vector<std::uint32_t>& members,
                                  std::vector<Eigen::Vector3f> seeds, std::size_t iterations) {
  std::vector<ViewpointGroup> groups;
  for (std::size_t it = 0; it <= iterations; ++it) {
    groups.assign(seeds.size(), {});
    for (std::uint32_t m : members) groups[nearest_seed(vps[m].position, seeds)].members.push_back(m);
    std::erase_if(groups, [](const ViewpointGroup& g) { return g.members.empty(); });
    seeds.clear();
    for (auto& g : groups) {
      g.centroid = centroid_of(vps, g.members);
      seeds.push_back(g.centroid);
    }
  }
  return groups;
}

bool acceptable(const ViewpointGroup& g, const std::vector<Viewpoint>& vps, const TriangleBvh& bvh, float radius) {
  for (std::uint32_t m : g.members)
    if ((vps[m].position - g.centroid).norm() > radius) return false;
  // Convex in the paper's sense: every member sees every other past the mesh, so the order
  // inside the group needs no collision checks.
  for (std::size_t i = 0; i < g.members.size(); ++i)
    for (std::size_t j = i + 1; j < g.members.size(); ++j)
      if (bvh.segment_blocked(vps[g.members[i]].position, vps[g.members[j]].position)) return false;
  return true;
}

// An open path over `stops` nodes from `start`, costs still to fill between the stops. With an
// `end`, one more node stands for it: the path must finish there, and the column into it is
// each stop's time_to_end(i). Callers drop that node (index `stops`) from the result.
template <typename TimeToEnd>
AtspProblem open_path(std::size_t stops, long start, const Eigen::Vector3f* end, TimeToEnd&& time_to_end) {
  AtspProblem p;
  p.n = stops + (end != nullptr ? 1 : 0);
  p.start = start;
  p.cost.assign(p.n * p.n, 0.0);
  if (end != nullptr) {
    p.end = long(stops);
    for (std::size_t i = 0; i < stops; ++i) p.cost[i * p.n + stops] = time_to_end(i);
  }
  return p;
}

}  // namespace

platform::Status refine_order(const Viewpoint& drone, const std::vector<Viewpoint>& viewpoints, std::size_t keep,
                              const TriangleBvh& bvh, const RouteOptions& options, const Eigen::Vector3f* end,
                              std::vector<std::uint32_t>& order) {
  if (options.refine.max_kicks == 0 || order.size() < keep + 3) return platform::Status::ok();
  // Node 0 is where the free part starts (the drone, or the end of the kept prefix); with an
  // end, the last node stands for it.
  std::vector<const Viewpoint*> nodes{keep == 0 ? &drone : &viewpoints[order[keep - 1]]};
  for (std::size_t k = keep; k < order.size(); ++k) nodes.push_back(&viewpoints[order[k]]);
  const std::size_t stops = nodes.size();
  AtspProblem problem = open_path(stops, 0, end, [&](std::size_t i) { return time_to(*nodes[i], *end, options); });
  for (std::size_t i = 0; i < stops; ++i)
    for (std::size_t j = 0; j < stops; ++j)
      if (i != j) problem.cost[i * problem.n + j] = flight_time(*nodes[i], *nodes[j], options);
  // Legs the search is likely to use (each node's cheapest few, and the current route's) are
  // checked against the mesh; a blocked one costs three times its straight time, as between
  // groups. The rest are left straight: a route that takes one gets the roadmap detour anyway.
  // (The legs to the end are not: the return flies above the structure.)
  const std::size_t k = std::min(options.refine.candidates, stops - 1);
  std::vector<std::size_t> by_cost(stops);
  auto penalise = [&](std::size_t i, std::size_t j) {
    if (bvh.segment_blocked(nodes[i]->position, nodes[j]->position)) problem.cost[i * problem.n + j] *= 3.0;
  };
  for (std::size_t i = 0; i < stops; ++i) {
    std::iota(by_cost.begin(), by_cost.end(), 0);
    std::partial_sort(by_cost.begin(), by_cost.begin() + std::ptrdiff_t(k + 1), by_cost.end(), [&](std::size_t a, std::size_t b) {
      return (a == i ? kInf : problem.cost[i * problem.n + a]) < (b == i ? kInf : problem.cost[i * problem.n + b]);
    });
    for (std::size_t q = 0; q < k; ++q) penalise(i, by_cost[q]);
  }
  problem.initial.resize(problem.n);
  std::iota(problem.initial.begin(), problem.initial.end(), 0);
  for (std::size_t i = 0; i + 1 < stops; ++i) penalise(i, i + 1);
  AtspResult result;
  if (auto status = solve_atsp(problem, options.refine, result); !status.is_ok()) return status;
  std::vector<std::uint32_t> refined(order.begin(), order.begin() + std::ptrdiff_t(keep));
  for (std::size_t r = 1; r < result.order.size(); ++r)
    if (result.order[r] < stops) refined.push_back(order[keep + result.order[r] - 1]);
  order = std::move(refined);
  return platform::Status::ok();
}

double time_to(const Viewpoint& a, const Eigen::Vector3f& end, const RouteOptions& options) {
  return double((a.position - end).norm()) / options.max_speed;
}

double flight_time(const Viewpoint& a, const Viewpoint& b, const RouteOptions& options) {
  const double travel = double((a.position - b.position).norm()) / options.max_speed;
  const double yaw = std::abs(double(wrapped_angle(b.yaw - a.yaw))) / options.yaw_rate;
  const double pitch = std::abs(double(b.pitch - a.pitch)) / options.pitch_rate;
  return std::max({travel, yaw, pitch});
}

std::vector<std::uint32_t> skeleton_pieces(const std::vector<Eigen::Vector3f>& inliers, const TriangleBvh& bvh,
                                           float piece_length) {
  const std::size_t n = inliers.size();
  std::vector<std::uint32_t> piece(n, 0);
  if (n == 0) return piece;
  // Candidate edges: each inlier to its nearest few, kept where the segment stays inside (no
  // crossing between two inside points).
  std::vector<std::vector<std::pair<std::uint32_t, float>>> adjacency(n);
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::iota(order.begin(), order.end(), 0U);
    const std::size_t k = std::min(kSkeletonNeighbours + 1, n);
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return (inliers[a] - inliers[i]).squaredNorm() < (inliers[b] - inliers[i]).squaredNorm();
    });
    for (std::size_t q = 0; q < k; ++q) {
      const std::uint32_t j = order[q];
      if (j == i || bvh.count_crossings(inliers[i], inliers[j]) != 0) continue;
      const float d = (inliers[i] - inliers[j]).norm();
      adjacency[i].push_back({j, d});
      adjacency[j].push_back({i, d});
    }
  }
  // Prim's tree per connected component, each grown from its lowest inlier; a node starts a new
  // piece when the tree distance from its piece's first node would exceed piece_length.
  std::vector<std::uint8_t> in_tree(n, 0);
  std::vector<float> along(n, 0);
  std::uint32_t pieces = 0;
  using Item = std::tuple<float, std::uint32_t, std::uint32_t>;  // edge length, node, parent
  for (;;) {
    std::uint32_t root = std::uint32_t(n);
    for (std::uint32_t i = 0; i < n; ++i)
      if (in_tree[i] == 0 && (root == n || inliers[i].z() < inliers[root].z())) root = i;
    if (root == n) break;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    open.push({0.0F, root, root});
    while (!open.empty()) {
      const auto [w, u, parent] = open.top();
      open.pop();
      if (in_tree[u] != 0) continue;
      in_tree[u] = 1;
      if (u == parent || along[parent] + w > piece_length) {
        piece[u] = pieces++;
        along[u] = 0;
      } else {
        piece[u] = piece[parent];
        along[u] = along[parent] + w;
      }
      for (const auto& [v, d] : adjacency[u])
        if (in_tree[v] == 0) open.push({d, v, u});
    }
  }
  return piece;
}

std::vector<ViewpointGroup> group_viewpoints(const std::vector<Viewpoint>& viewpoints,
                                             const std::vector<Eigen::Vector3f>& inliers,
                                             const std::vector<std::uint32_t>& inlier_piece,
                                             const std::vector<Eigen::Vector3f>& seeds, const TriangleBvh& bvh,
                                             const RouteOptions& options) {
  std::vector<ViewpointGroup> out;
  if (viewpoints.empty()) return out;
  // Viewpoints no seed speaks for (all of them without history) start from their skeleton
  // piece: the piece of the nearest inlier.
  std::vector<Eigen::Vector3f> start = seeds;
  std::vector<std::vector<std::uint32_t>> by_piece;
  for (std::uint32_t v = 0; v < viewpoints.size(); ++v) {
    const Eigen::Vector3f& p = viewpoints[v].position;
    if (!seeds.empty() && (seeds[nearest_seed(p, seeds)] - p).norm() <= options.group_radius) continue;
    std::uint32_t piece = 0;
    if (!inliers.empty()) piece = inlier_piece[nearest_seed(p, inliers)];
    if (piece >= by_piece.size()) by_piece.resize(piece + 1);
    by_piece[piece].push_back(v);
  }
  for (const auto& members : by_piece)
    if (!members.empty()) start.push_back(centroid_of(viewpoints, members));
  std::vector<std::uint32_t> all(viewpoints.size());
  std::iota(all.begin(), all.end(), 0U);
  // Seeded from last cycle, one assignment only: Lloyd steps would let the groups drift away
  // from the ones the drone is flying, which is what the seeding is for.
  std::vector<ViewpointGroup> queue = lloyd(viewpoints, all, start, seeds.empty() ? options.lloyd_iterations : 0);
  // Split until every group is within R_g and mutually visible.
  while (!queue.empty()) {
    ViewpointGroup g = std::move(queue.back());
    queue.pop_back();
    if (g.members.size() <= 1 || acceptable(g, viewpoints, bvh, options.group_radius)) {
      out.push_back(std::move(g));
      continue;
    }
    // Two seeds far apart: the member farthest from the centroid and the one farthest from it.
    auto farthest_from = [&](const Eigen::Vector3f& q) {
      return *std::max_element(g.members.begin(), g.members.end(), [&](std::uint32_t a, std::uint32_t b) {
        return (viewpoints[a].position - q).squaredNorm() < (viewpoints[b].position - q).squaredNorm();
      });
    };
    const std::uint32_t a = farthest_from(g.centroid);
    const std::uint32_t b = farthest_from(viewpoints[a].position);
    auto halves = lloyd(viewpoints, g.members, {viewpoints[a].position, viewpoints[b].position}, 3);
    if (halves.size() < 2) {  // all members at one spot
      out.push_back(std::move(g));
      continue;
    }
    for (auto& h : halves) queue.push_back(std::move(h));
  }
  // A stable order (by centroid) so that group indices do not depend on the split order.
  std::sort(out.begin(), out.end(), [](const ViewpointGroup& x, const ViewpointGroup& y) {
    return std::tie(x.centroid.x(), x.centroid.y(), x.centroid.z()) < std::tie(y.centroid.x(), y.centroid.y(), y.centroid.z());
  });
  return out;
}

platform::Status plan_route(const Viewpoint& drone, const std::vector<Viewpoint>& viewpoints,
                            std::vector<ViewpointGroup> groups, const std::vector<std::uint32_t>& matched_prefix,
                            long lead, const TriangleBvh& bvh, const RouteOptions& options, const Eigen::Vector3f* end,
                            platform::WorkerPool* pool, GlobalRoute& out) {
  out = {};
  out.groups = std::move(groups);
  const std::size_t n = viewpoints.size(), ng = out.groups.size();
  if (n == 0) return platform::Status::ok();
  for (std::uint32_t g : matched_prefix)
    if (g >= ng) return platform::Status::error("route: fixed group " + std::to_string(g) + " of " + std::to_string(ng));
  if (lead >= long(n)) return platform::Status::error("route: lead viewpoint " + std::to_string(lead) + " of " + std::to_string(n));
  // The lead's group first, then the matched groups.
  std::vector<std::uint32_t> fixed_prefix;
  std::uint32_t lead_group = std::uint32_t(ng);
  for (std::uint32_t g = 0; g < ng && lead >= 0; ++g)
    if (std::find(out.groups[g].members.begin(), out.groups[g].members.end(), std::uint32_t(lead)) != out.groups[g].members.end())
      lead_group = g;
  if (lead_group < ng) fixed_prefix.push_back(lead_group);
  for (std::uint32_t g : matched_prefix)
    if (g != lead_group) fixed_prefix.push_back(g);
  // Roadmap nodes: the viewpoints, then the drone.
  std::vector<Viewpoint> nodes = viewpoints;
  nodes.push_back(drone);
  const auto drone_node = std::uint32_t(n);
  detail::Roadmap roadmap(nodes, bvh, options.roadmap_radius);
  auto leg_time = [&](std::uint32_t a, std::uint32_t b) {
    const double direct = flight_time(nodes[a], nodes[b], options);
    if (!bvh.segment_blocked(nodes[a].position, nodes[b].position)) return direct;
    double length = 0;
    if (roadmap.path(a, b, &length).empty()) return 3.0 * direct;  // no known way round: discourage it
    return std::max(direct, length / options.max_speed);
  };
  // Each group is represented by its member nearest its centroid.
  std::vector<std::uint32_t> medoid(ng);
  for (std::size_t g = 0; g < ng; ++g)
    medoid[g] = *std::min_element(out.groups[g].members.begin(), out.groups[g].members.end(), [&](auto a, auto b) {
      return (viewpoints[a].position - out.groups[g].centroid).squaredNorm() <
             (viewpoints[b].position - out.groups[g].centroid).squaredNorm();
    });

  // First level: the fixed prefix, then an open path over the other groups from its end.
  std::vector<std::uint8_t> fixed(ng, 0);
  for (std::uint32_t g : fixed_prefix) fixed[g] = 1;
  std::vector<std::uint32_t> free_groups;
  for (std::uint32_t g = 0; g < ng; ++g)
    if (fixed[g] == 0) free_groups.push_back(g);
  out.group_sequence = fixed_prefix;
  out.fixed_groups = fixed_prefix.size();
  if (!free_groups.empty()) {
    const std::uint32_t from = fixed_prefix.empty() ? drone_node : medoid[fixed_prefix.back()];
    const std::size_t stops = free_groups.size() + 1;  // the start, then the groups; then the end, if any
    auto node_of = [&](std::size_t i) { return i == 0 ? from : medoid[free_groups[i - 1]]; };
    AtspProblem level1 = open_path(stops, 0, end, [&](std::size_t i) { return time_to(nodes[node_of(i)], *end, options); });
    for (std::size_t i = 0; i < stops; ++i)
      for (std::size_t j = 1; j < stops; ++j)
        if (i != j) level1.cost[i * level1.n + j] = leg_time(node_of(i), node_of(j));
    AtspResult r;
    auto status = solve_atsp(level1, options.group_order, r);
    if (!status.is_ok()) return status;
    for (std::size_t k = 1; k < r.order.size(); ++k)
      if (r.order[k] < stops) out.group_sequence.push_back(free_groups[r.order[k] - 1]);
  }

  // Second level: each group entered at its member nearest the previous group's medoid (the
  // drone for the first), then an open path inside it; independent, so solved in parallel.
  std::vector<std::vector<std::uint32_t>> inside(ng);
  std::vector<platform::Status> results(ng, platform::Status::ok());
  auto solve_group = [&](std::size_t k) {
    const std::uint32_t g = out.group_sequence[k];
    const auto& members = out.groups[g].members;
    const Eigen::Vector3f from = k == 0 ? drone.position : viewpoints[medoid[out.group_sequence[k - 1]]].position;
    const std::size_t entry =
        k == 0 && g == lead_group
            ? std::size_t(std::find(members.begin(), members.end(), std::uint32_t(lead)) - members.begin())
            : std::size_t(std::min_element(members.begin(), members.end(), [&](auto a, auto b) {
                return (viewpoints[a].position - from).squaredNorm() < (viewpoints[b].position - from).squaredNorm();
              }) - members.begin());
    if (members.size() == 1) {
      inside[g] = members;
      return;
    }
    // The last group's path heads for the route's end; the others' end anywhere (the next
    // group is entered at its member nearest this group's medoid).
    const bool to_end = end != nullptr && k + 1 == out.group_sequence.size();
    const std::size_t stops = members.size();
    AtspProblem level2 = open_path(stops, long(entry), to_end ? end : nullptr,
                                   [&](std::size_t i) { return time_to(viewpoints[members[i]], *end, options); });
    for (std::size_t i = 0; i < stops; ++i)
      for (std::size_t j = 0; j < stops; ++j)
        if (i != j) level2.cost[i * level2.n + j] = flight_time(viewpoints[members[i]], viewpoints[members[j]], options);
    AtspResult r;
    results[g] = solve_atsp(level2, options.within_group, r);
    for (std::size_t i : r.order)
      if (i < stops) inside[g].push_back(members[i]);
  };
  if (pool != nullptr) {
    pool->run(out.group_sequence.size(), solve_group);
  } else {
    for (std::size_t k = 0; k < out.group_sequence.size(); ++k) solve_group(k);
  }
  for (const auto& s : results)
    if (!s.is_ok()) return s;
  for (std::uint32_t g : out.group_sequence)
    for (std::uint32_t v : inside[g]) out.order.push_back(v);
  std::size_t fixed_count = 0;
  for (std::uint32_t g : fixed_prefix) fixed_count += out.groups[g].members.size();
  if (auto status = refine_order(drone, viewpoints, fixed_count, bvh, options, end, out.order); !status.is_ok()) return status;

  // The path: straight legs, or where the straight leg crosses the mesh the roadmap's detour, or
  // where the roadmap knows no way round, the way over the mesh's top. Without that the leg went
  // through the predicted building, and the local planner, whose map window is 15 m tall and
  // whose search keeps within 3 m of the leg's box, held the drone at the near wall (fire station,
  // synchronous seed 2: the lead 27 m away on the far side, over an 11.4 m roof). Only the path
  // takes the way over: the order still counts such a leg at 3x its direct time (with the way
  // over as its cost, seed 3 flew 574.2 s against 535.4 s).
  std::uint32_t at = drone_node;
  for (std::uint32_t v : out.order) {
    if (bvh.segment_blocked(nodes[at].position, nodes[v].position)) {
      const auto waypoint = [&](const Eigen::Vector3f& p) {
        RouteWaypoint w;
        w.pose = viewpoints[v];  // the gimbal turns towards the next view on the way
        w.pose.position = p;
        out.path.push_back(w);
      };
      const auto detour = roadmap.path(at, v, nullptr);
      if (!detour.empty()) {
        for (std::size_t k = 1; k + 1 < detour.size(); ++k) waypoint(nodes[detour[k]].position);
      } else if (const auto over = detail::way_over_the_mesh(roadmap, at, v, options.over_mesh_clearance)) {
        for (const Eigen::Vector3f& p : *over) waypoint(p);
        ++out.legs_over_mesh;
      } else {
        ++out.legs_through_mesh;
      }
    }
    out.path.push_back({viewpoints[v], long(v)});
    at = v;
  }
  Viewpoint previous = drone;
  for (const RouteWaypoint& w : out.path) {
    out.length += double((w.pose.position - previous.position).norm());
    out.flight_time += flight_time(previous, w.pose, options);
    previous = w.pose;
  }
  return platform::Status::ok();
}

}  // namespace flyco::planning
