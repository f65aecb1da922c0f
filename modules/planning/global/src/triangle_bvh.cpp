// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/triangle_bvh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

namespace flyco::planning {
namespace {

constexpr std::uint32_t kLeafSize = 4;
constexpr int kStackDepth = 64;  // a median split over 2^32 triangles is 32 deep

// Slab test of the segment origin + t * dir, t in [0, t_max], against a box, branch-free over
// the three axes (a zero direction component gives +-inf, which the min/max orders correctly;
// the rare 0 * inf NaN of a ray in a slab's face plane counts as a miss there).
bool segment_meets_box(const Eigen::Vector3f& origin, const Eigen::Vector3f& inv_dir, float t_max,
                       const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const Eigen::Array3f a = (lo - origin).array() * inv_dir.array();
  const Eigen::Array3f b = (hi - origin).array() * inv_dir.array();
  const float t0 = std::max(a.min(b).maxCoeff(), 0.0F);
  const float t1 = std::min(a.max(b).minCoeff(), t_max);
  return t0 <= t1;
}

float box_distance_sq(const Eigen::Vector3f& p, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const Eigen::Vector3f d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0F);
  return d.squaredNorm();
}

// Moller-Trumbore, both faces: the parameter t along dir of the crossing, or a negative value.
float crossing(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, const Eigen::Vector3f& a,
               const Eigen::Vector3f& ab, const Eigen::Vector3f& ac) {
  const Eigen::Vector3f pvec = dir.cross(ac);
  const float det = ab.dot(pvec);
  if (std::abs(det) < 1e-12F) return -1;
  const float inv = 1.0F / det;
  const Eigen::Vector3f tvec = origin - a;
  const float u = tvec.dot(pvec) * inv;
  if (u < 0 || u > 1) return -1;
  const Eigen::Vector3f qvec = tvec.cross(ab);
  const float v = dir.dot(qvec) * inv;
  if (v < 0 || u + v > 1) return -1;
  return ac.dot(qvec) * inv;
}

// The closest point of triangle (a, a+ab, a+ac) to p, by the Voronoi region of p (vertices,
// edges, face), as in Ericson, Real-Time Collision Detection, 5.1.5.
ClosestPoint closest_on_triangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& ab,
                                 const Eigen::Vector3f& ac) {
  ClosestPoint out;
  auto done = [&](const Eigen::Vector3f& q, ClosestFeature f) {
    out.point = q;
    out.feature = f;
    out.distance = (p - q).norm();
    return out;
  };
  const Eigen::Vector3f ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return done(a, ClosestFeature::kVertex0);
  const Eigen::Vector3f bp = ap - ab;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return done(a + ab, ClosestFeature::kVertex1);
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return done(a + ab * (d1 / (d1 - d3)), ClosestFeature::kEdge0);
  const Eigen::Vector3f cp = ap - ac;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return done(a + ac, ClosestFeature::kVertex2);
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return done(a + ac * (d2 / (d2 - d6)), ClosestFeature::kEdge2);
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return done(a + ab + (ac - ab) * w, ClosestFeature::kEdge1);
  }
  const float denom = 1.0F / (va + vb + vc);
  return done(a + ab * (vb * denom) + ac * (vc * denom), ClosestFeature::kFace);
}

}  // namespace

void TriangleBvh::build(const SurfaceMesh& mesh) {
  nodes_.clear();
  corners_.clear();
  tri_index_.clear();
  std::vector<BuildItem> items;
  const std::size_t nv = mesh.vertices.size();
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= nv || tri[1] >= nv || tri[2] >= nv) continue;
    items.push_back({t, (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0F});
  }
  if (items.empty()) return;
  nodes_.reserve(2 * items.size() / kLeafSize + 2);
  build_range(0, std::uint32_t(items.size()), items);
  tri_index_.resize(items.size());
  for (std::size_t s = 0; s < items.size(); ++s) tri_index_[s] = items[s].triangle;
  corners_.resize(tri_index_.size());
  for (std::size_t s = 0; s < tri_index_.size(); ++s) {
    const auto& tri = mesh.triangles[tri_index_[s]];
    const Eigen::Vector3f& a = mesh.vertices[tri[0]];
    corners_[s] = {a, mesh.vertices[tri[1]] - a, mesh.vertices[tri[2]] - a};
  }
  // The tree was split on centroids only; the boxes are filled in now, from the leaves up
  // (children always come after their parent).
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& n = nodes_[i];
    if (n.count > 0) {
      n.lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
      n.hi = -n.lo;
      for (std::uint32_t s = n.first; s < n.first + n.count; ++s) {
        const Corners& c = corners_[s];
        for (const Eigen::Vector3f& q : {c.a, Eigen::Vector3f(c.a + c.ab), Eigen::Vector3f(c.a + c.ac)}) {
          n.lo = n.lo.cwiseMin(q);
          n.hi = n.hi.cwiseMax(q);
        }
      }
    } else {
      const Node& l = nodes_[i + 1];
      const Node& r = nodes_[n.first];
      n.lo = l.lo.cwiseMin(r.lo);
      n.hi = l.hi.cwiseMax(r.hi);
    }
  }
}

std::uint32_t TriangleBvh::build_range(std::uint32_t begin, std::uint32_t end, std::vector<BuildItem>& items) {
  const auto index = std::uint32_t(nodes_.size());
  nodes_.push_back({});
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  Eigen::Vector3f lo = items[begin].centroid, hi = items[begin].centroid;
  for (std::uint32_t s = begin; s < end; ++s) {
    lo = lo.cwiseMin(items[s].centroid);
    hi = hi.cwiseMax(items[s].centroid);
  }
  Eigen::Index axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  // Partition the slots [begin, end) at the median centroid on that axis.
  std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                   [axis](const BuildItem& x, const BuildItem& y) { return x.centroid[axis] < y.centroid[axis]; });
  build_range(begin, mid, items);  // the left child is index + 1
  const std::uint32_t right = build_range(mid, end, items);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

// Depth-first over the nodes whose box `enter` accepts; `leaf` sees each triangle slot of an
// accepted leaf and returns true to end the search.
template <class Enter, class Leaf>
void TriangleBvh::traverse(Enter enter, Leaf leaf) const {
  if (nodes_.empty()) return;
  std::array<std::uint32_t, kStackDepth> stack{};
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!enter(n.lo, n.hi)) continue;
    if (n.count > 0) {
      for (std::uint32_t s = n.first; s < n.first + n.count; ++s)
        if (leaf(s)) return;
    } else {
      stack[top++] = n.first;
      stack[top++] = std::uint32_t(&n - nodes_.data()) + 1;
    }
  }
}

std::size_t TriangleBvh::count_crossings(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
  const Eigen::Vector3f dir = b - a;
  const Eigen::Vector3f inv = dir.cwiseInverse();
  std::size_t count = 0;
  traverse([&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) { return segment_meets_box(a, inv, 1.0F, lo, hi); },
           [&](std::uint32_t s) {
             const float t = crossing(a, dir, corners_[s].a, corners_[s].ab, corners_[s].ac);
             if (t > 0 && t < 1) ++count;
             return false;
           });
  return count;
}

float TriangleBvh::first_crossing(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float min_t) const {
  float best = 2;
  const Eigen::Vector3f dir = b - a;
  const Eigen::Vector3f inv = dir.cwiseInverse();
  traverse(
      [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) { return segment_meets_box(a, inv, std::min(best, 1.0F), lo, hi); },
      [&](std::uint32_t s) {
        const float t = crossing(a, dir, corners_[s].a, corners_[s].ab, corners_[s].ac);
        if (t > min_t && t < 1 && t < best) best = t;
        return false;
      });
  return best;
}

bool TriangleBvh::segment_blocked(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float end_margin) const {
  const Eigen::Vector3f dir = b - a;
  const float length = dir.norm();
  if (length <= end_margin) return false;
  const float t_max = 1.0F - end_margin / length;
  const Eigen::Vector3f inv = dir.cwiseInverse();
  bool blocked = false;
  traverse([&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) { return segment_meets_box(a, inv, t_max, lo, hi); },
           [&](std::uint32_t s) {
             const float t = crossing(a, dir, corners_[s].a, corners_[s].ab, corners_[s].ac);
             blocked = t > 1e-6F && t < t_max;
             return blocked;
           });
  return blocked;
}

ClosestPoint TriangleBvh::closest(const Eigen::Vector3f& p, float max_distance) const {
  ClosestPoint best;
  best.distance = std::numeric_limits<float>::infinity();
  if (nodes_.empty()) return best;
  float best_sq = max_distance * max_distance;
  std::array<std::uint32_t, kStackDepth> stack{};
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (box_distance_sq(p, n.lo, n.hi) > best_sq) continue;
    if (n.count > 0) {
      for (std::uint32_t s = n.first; s < n.first + n.count; ++s) {
        const ClosestPoint c = closest_on_triangle(p, corners_[s].a, corners_[s].ab, corners_[s].ac);
        if (c.distance * c.distance <= best_sq) {
          best = c;
          best.triangle = tri_index_[s];
          best_sq = c.distance * c.distance;
        }
      }
    } else {
      // Nearer child last, so it is popped first and tightens the bound early.
      const auto left = std::uint32_t(&n - nodes_.data()) + 1, right = n.first;
      const bool left_nearer = box_distance_sq(p, nodes_[left].lo, nodes_[left].hi) <
                               box_distance_sq(p, nodes_[right].lo, nodes_[right].hi);
      stack[top++] = left_nearer ? right : left;
      stack[top++] = left_nearer ? left : right;
    }
  }
  return best;
}

bool TriangleBvh::any_within(const Eigen::Vector3f& p, float radius) const {
  const float r_sq = radius * radius;
  bool found = false;
  traverse([&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) { return box_distance_sq(p, lo, hi) <= r_sq; },
           [&](std::uint32_t s) {
             found = closest_on_triangle(p, corners_[s].a, corners_[s].ab, corners_[s].ac).distance <= radius;
             return found;
           });
  return found;
}

}  // namespace flyco::planning
