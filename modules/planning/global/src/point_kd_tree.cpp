// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/point_kd_tree.hpp"

#include <nanoflann.hpp>

namespace flyco::planning {
namespace {

// nanoflann's dataset concept over the copied points.
struct Cloud {
  const std::vector<Eigen::Vector3f>* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][Eigen::Index(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;  // let nanoflann compute it
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3, std::uint32_t>;

}  // namespace

struct PointKdTree::Index {
  std::vector<Eigen::Vector3f> points;
  Cloud cloud;
  Tree tree;
  explicit Index(std::span<const Eigen::Vector3f> p)
      : points(p.begin(), p.end()), cloud{&points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
};

PointKdTree::PointKdTree() = default;
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

void PointKdTree::build(std::span<const Eigen::Vector3f> points) {
  index_.reset();
  if (points.empty()) return;
  index_ = std::make_unique<Index>(points);
  index_->tree.buildIndex();
}

std::size_t PointKdTree::size() const { return index_ ? index_->points.size() : 0; }
const Eigen::Vector3f& PointKdTree::point(std::size_t i) const { return index_->points[i]; }

std::size_t PointKdTree::nearest(const Eigen::Vector3f& q) const {
  if (!index_) return 0;
  std::uint32_t index = 0;
  float distance_sq = 0;
  index_->tree.knnSearch(q.data(), 1, &index, &distance_sq);
  return index;
}

void PointKdTree::within(const Eigen::Vector3f& q, float radius, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (!index_) return;
  // nanoflann 1.4 takes the squared radius for the L2 metric and returns (index, squared distance).
  std::vector<std::pair<std::uint32_t, float>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  index_->tree.radiusSearch(q.data(), radius * radius, matches, params);
  out.reserve(matches.size());
  for (const auto& m : matches) out.push_back(m.first);
}

bool PointKdTree::any_within(const Eigen::Vector3f& q, float radius) const {
  if (!index_) return false;
  std::uint32_t index = 0;
  float distance_sq = 0;
  index_->tree.knnSearch(q.data(), 1, &index, &distance_sq);
  return distance_sq <= radius * radius;
}

void PointKdTree::near_mask(std::span<const Eigen::Vector3f> queries, float radius, std::vector<std::uint8_t>& out) const {
  out.assign(queries.size(), 0);
  for (std::size_t i = 0; i < queries.size(); ++i) out[i] = any_within(queries[i], radius) ? 1 : 0;
}

}  // namespace flyco::planning
