// SPDX-License-Identifier: Apache-2.0
#pragma once
// Nearest-neighbour and radius queries over a fixed set of 3D points (the inliers, the mesh
// vertices, the viewpoint candidates), backed by nanoflann. The points are copied in, so the
// tree owns everything it answers from; read-only after build(), so safe from several threads.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace flyco::planning {

class PointKdTree {
 public:
  PointKdTree();
  ~PointKdTree();
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;

  void build(std::span<const Eigen::Vector3f> points);
  std::size_t size() const;
  const Eigen::Vector3f& point(std::size_t i) const;

  // Index of the point nearest to q; 0 when the tree is empty (check size() first).
  std::size_t nearest(const Eigen::Vector3f& q) const;
  // Indices of the points within `radius` of q (unordered), written over `out`.
  void within(const Eigen::Vector3f& q, float radius, std::vector<std::uint32_t>& out) const;
  // Whether a point lies within `radius` of q (false for an empty tree). Allocates nothing.
  bool any_within(const Eigen::Vector3f& q, float radius) const;
  // out[i] = 1 where a point lies within `radius` of queries[i], else 0 (all 0 for an empty
  // tree); `out` is resized to the queries.
  void near_mask(std::span<const Eigen::Vector3f> queries, float radius, std::vector<std::uint8_t>& out) const;

 private:
  struct Index;  // on the heap, so that the tree's pointer to its points survives a move
  std::unique_ptr<Index> index_;
};

}  // namespace flyco::planning
