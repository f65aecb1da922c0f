// SPDX-License-Identifier: Apache-2.0
#pragma once
// Private to route_planning.cpp: the ways a route takes where the straight leg between two
// viewpoints crosses the predicted mesh. First the roadmap of mutually visible viewpoints (and the
// drone); where the two ends lie in different parts of it, the way over the mesh's top.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning::detail {

// Shortest paths over the roadmap: an edge joins two nodes no farther apart than `radius` whose
// segment crosses no triangle. Built on the first query (most cycles have no blocked leg).
class Roadmap {
 public:
  Roadmap(const std::vector<Viewpoint>& nodes, const TriangleBvh& bvh, float radius)
      : nodes_(nodes), bvh_(bvh), radius_(radius) {}

  // Node path from a to b (both included), empty when they are not connected.
  std::vector<std::uint32_t> path(std::uint32_t a, std::uint32_t b, double* length);

  // Distances from `source` to every node (infinite where not connected) and each node's
  // predecessor on its shortest path (the node count for the source and the unreached).
  struct Tree {
    std::vector<double> distance;
    std::vector<std::uint32_t> previous;
  };
  Tree shortest_from(std::uint32_t source, std::uint32_t stop_at);

  const std::vector<Viewpoint>& nodes() const { return nodes_; }
  const TriangleBvh& bvh() const { return bvh_; }

 private:
  void build();

  const std::vector<Viewpoint>& nodes_;
  const TriangleBvh& bvh_;
  float radius_;
  bool built_ = false;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adjacency_;
};

// The way from node a to node b over the mesh, for a leg the roadmap knows no way round: from a
// to a foot whose column up to `clearance` above the mesh's top is free, up, across, down onto a
// foot on b's side, and on to b. A side's feet are the nodes the roadmap joins to its end, and,
// when the end's own column is blocked (a viewpoint under an overhang), spots stepped out level
// from the end; the pair giving the shortest way in all is taken. Returns the waypoints between
// a and b, or nothing when a side has no foot (an end shut in by the mesh).
std::optional<std::vector<Eigen::Vector3f>> way_over_the_mesh(Roadmap& roadmap, std::uint32_t a, std::uint32_t b, float clearance);

}  // namespace flyco::planning::detail
