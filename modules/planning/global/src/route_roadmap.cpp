// SPDX-License-Identifier: Apache-2.0
#include "route_roadmap.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace flyco::planning::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Stepping out from under an overhang: 1 m steps up to 8 m (a recess or a canopy a few metres
// deep), to a spot with the viewpoints' safe distance (1 m) to the mesh.
constexpr float kStepOut = 1.0F, kStepOutMax = 8.0F, kStepOutRoom = 1.0F;

// Node path from the tree's source to `to` (both included), empty when `to` is not reached.
std::vector<std::uint32_t> path_to(const Roadmap::Tree& tree, std::uint32_t to) {
  std::vector<std::uint32_t> out;
  if (!std::isfinite(tree.distance[to])) return out;
  const auto none = std::uint32_t(tree.previous.size());
  for (std::uint32_t v = to; v != none; v = tree.previous[v]) out.push_back(v);
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace

void Roadmap::build() {
  if (built_) return;
  built_ = true;
  adjacency_.assign(nodes_.size(), {});
  for (std::uint32_t i = 0; i < nodes_.size(); ++i)
    for (std::uint32_t j = i + 1; j < nodes_.size(); ++j) {
      const float d = (nodes_[i].position - nodes_[j].position).norm();
      if (d > radius_ || bvh_.segment_blocked(nodes_[i].position, nodes_[j].position)) continue;
      adjacency_[i].push_back({j, d});
      adjacency_[j].push_back({i, d});
    }
}

Roadmap::Tree Roadmap::shortest_from(std::uint32_t source, std::uint32_t stop_at) {
  build();
  const std::size_t n = nodes_.size();
  Tree tree{std::vector<double>(n, kInf), std::vector<std::uint32_t>(n, std::uint32_t(n))};
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  tree.distance[source] = 0;
  open.push({0, source});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > tree.distance[u]) continue;
    if (u == stop_at) break;
    for (const auto& [v, w] : adjacency_[u])
      if (d + w < tree.distance[v]) {
        tree.distance[v] = d + w;
        tree.previous[v] = u;
        open.push({tree.distance[v], v});
      }
  }
  return tree;
}

std::vector<std::uint32_t> Roadmap::path(std::uint32_t a, std::uint32_t b, double* length) {
  const Tree tree = shortest_from(a, b);
  if (length != nullptr && std::isfinite(tree.distance[b])) *length = tree.distance[b];
  return path_to(tree, b);
}

std::optional<std::vector<Eigen::Vector3f>> way_over_the_mesh(Roadmap& roadmap, std::uint32_t a, std::uint32_t b, float clearance) {
  const TriangleBvh& bvh = roadmap.bvh();
  const Eigen::AlignedBox3f box = bvh.bounds();
  if (box.isEmpty()) return std::nullopt;
  const float top = box.max().z() + clearance;
  const auto& nodes = roadmap.nodes();
  const auto above = [&](const Eigen::Vector3f& p) { return Eigen::Vector3f(p.x(), p.y(), std::max(p.z(), top)); };
  const auto column_free = [&](const Eigen::Vector3f& p) { return !bvh.segment_blocked(p, above(p)); };

  // Where the way can go up (or come down) on one side: a node the roadmap reaches from that
  // side's end, or a spot moved out level from the end itself.
  struct Foot {
    Eigen::Vector3f position;
    double reach;        // m from the end to the foot, along the roadmap and then level
    std::uint32_t node;  // the roadmap node the way leaves from towards the foot
  };
  const auto feet_of = [&](std::uint32_t end, const Roadmap::Tree& tree) {
    std::vector<Foot> feet;
    for (std::uint32_t i = 0; i < nodes.size(); ++i)
      if (std::isfinite(tree.distance[i]) && column_free(nodes[i].position)) feet.push_back({nodes[i].position, tree.distance[i], i});
    // The end under an overhang with no node out from under it (a viewpoint in a recess sees
    // no other within the roadmap's reach): step out level from it, nearest first on each of
    // eight headings, to a spot with room round it and a free column.
    const Eigen::Vector3f& e = nodes[end].position;
    if (!column_free(e))
      for (int heading = 0; heading < 8; ++heading) {
        const float angle = float(heading) * float(M_PI) / 4.0F;
        const Eigen::Vector3f step(std::cos(angle), std::sin(angle), 0.0F);
        for (float d = kStepOut; d <= kStepOutMax + 1e-3F; d += kStepOut) {
          const Eigen::Vector3f p = e + d * step;
          if (bvh.segment_blocked(e, p)) break;
          if (bvh.closest(p, kStepOutRoom).distance < kStepOutRoom || !column_free(p)) continue;
          feet.push_back({p, double(d), end});
          break;
        }
      }
    return feet;
  };
  const Roadmap::Tree from_a = roadmap.shortest_from(a, std::uint32_t(nodes.size()));
  const Roadmap::Tree from_b = roadmap.shortest_from(b, std::uint32_t(nodes.size()));
  const std::vector<Foot> climbs = feet_of(a, from_a), descents = feet_of(b, from_b);
  double best = kInf;
  const Foot* climb = nullptr;
  const Foot* descent = nullptr;
  for (const Foot& u : climbs)
    for (const Foot& w : descents) {
      const double length = u.reach + double((above(u.position) - u.position).norm()) +
                            double((above(w.position) - above(u.position)).norm()) +
                            double((above(w.position) - w.position).norm()) + w.reach;
      if (length < best) {
        best = length;
        climb = &u;
        descent = &w;
      }
    }
  if (climb == nullptr) return std::nullopt;
  // Above the mesh's bounding box nothing blocks the crossing; checked all the same, since a
  // path through the mesh is what this function exists to avoid.
  if (bvh.segment_blocked(above(climb->position), above(descent->position))) return std::nullopt;
  std::vector<Eigen::Vector3f> way;
  Eigen::Vector3f last = nodes[a].position;
  const auto add = [&](const Eigen::Vector3f& p) {  // a foot already above the top adds no climb
    if (p != last) way.push_back(p);
    last = p;
  };
  for (std::uint32_t i : path_to(from_a, climb->node)) add(nodes[i].position);
  add(climb->position);
  add(above(climb->position));
  add(above(descent->position));
  if (descent->position != nodes[b].position) add(descent->position);
  std::vector<std::uint32_t> down = path_to(from_b, descent->node);  // from b to the descent's node
  std::reverse(down.begin(), down.end());
  for (std::uint32_t i : down)
    if (i != b) add(nodes[i].position);
  return way;
}

}  // namespace flyco::planning::detail
