// SPDX-License-Identifier: Apache-2.0
#pragma once
// A bounding-volume hierarchy over the predicted mesh's triangles: every geometric question the
// global planner asks of the mesh (inside tests, occlusion between a viewpoint and a vertex, how
// close a viewpoint is to the surface) goes through it.
//
// Written here rather than taken from Embree (which the simulator uses) because Debian packages
// Embree for amd64 only and this core must build for the Jetson; CGAL's AABB tree would pull
// GMP and Boost into the onboard binary for one query type. Median split on the longest axis of
// the centroids, leaves of up to four triangles; built once per planning cycle, read-only after,
// so queries are safe from several threads.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "flyco/planning/surface_mesh.hpp"

namespace flyco::planning {

// Where on a triangle the closest point lies; edges and vertices are the triangle's own
// (vertex k, edge k from vertex k to k+1).
enum class ClosestFeature : std::uint8_t { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

struct ClosestPoint {
  float distance = 0;  // m; infinity when nothing lies within the search radius
  std::uint32_t triangle = 0;
  ClosestFeature feature = ClosestFeature::kFace;
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
};

class TriangleBvh {
 public:
  // Keeps a copy of the triangles' corners; `mesh` need not outlive the tree. Triangles with a
  // vertex index out of range are left out (check_mesh refuses such meshes first).
  void build(const SurfaceMesh& mesh);

  bool empty() const { return nodes_.empty(); }
  // The box round every triangle (empty when there is none).
  Eigen::AlignedBox3f bounds() const {
    return nodes_.empty() ? Eigen::AlignedBox3f() : Eigen::AlignedBox3f(nodes_.front().lo, nodes_.front().hi);
  }
  std::size_t triangle_count() const { return tri_index_.size(); }

  // How many triangles the open segment a -> b crosses (both faces count; the parity says
  // whether a and b are on the same side of a closed surface).
  std::size_t count_crossings(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;

  // The fraction t in (min_t, 1) along a -> b of the nearest crossing, or a value > 1 if none.
  float first_crossing(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float min_t = 1e-4F) const;

  // Whether any triangle crosses the segment a -> b, leaving out its last `end_margin` metres
  // (so that a vertex of the mesh does not occlude itself).
  bool segment_blocked(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float end_margin = 0) const;

  // The nearest point of the mesh within `max_distance` of p.
  ClosestPoint closest(const Eigen::Vector3f& p, float max_distance) const;

  // Whether any part of the mesh lies within `radius` of p (cheaper than closest()).
  bool any_within(const Eigen::Vector3f& p, float radius) const;

 private:
  struct Node {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
    std::uint32_t first = 0;  // leaf: first triangle slot; inner: index of the right child
    std::uint32_t count = 0;  // triangles in a leaf; 0 for an inner node (its left child follows it)
  };
  struct Corners {
    Eigen::Vector3f a, ab, ac;  // a and the two edges from it
  };
  struct BuildItem {
    std::uint32_t triangle;
    Eigen::Vector3f centroid;
  };
  std::uint32_t build_range(std::uint32_t begin, std::uint32_t end, std::vector<BuildItem>& items);
  template <class Enter, class Leaf>
  void traverse(Enter enter, Leaf leaf) const;

  std::vector<Node> nodes_;
  std::vector<Corners> corners_;          // in tree order
  std::vector<std::uint32_t> tri_index_;  // tree slot -> triangle index in the mesh
};

}  // namespace flyco::planning
