// SPDX-License-Identifier: Apache-2.0
#include "flyco/planning/inside_tests.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "flyco/geometry/farthest_point_sampling.hpp"

namespace flyco::planning {
namespace {

// Three directions far from every axis and from each other, so that a building's axis-aligned
// edges are not grazed by all of them at once.
const std::array<Eigen::Vector3f, 3> kVoteDirections = {
    Eigen::Vector3f(0.2672F, 0.5345F, 0.8018F), Eigen::Vector3f(-0.7071F, 0.4082F, -0.5774F),
    Eigen::Vector3f(0.4364F, -0.8729F, 0.2182F)};

Eigen::Vector3f random_unit(std::mt19937_64& rng) {
  std::normal_distribution<float> g(0.0F, 1.0F);
  for (;;) {
    const Eigen::Vector3f v(g(rng), g(rng), g(rng));
    if (v.squaredNorm() > 1e-6F) return v.normalized();
  }
}

struct BoundingBox {
  Eigen::Vector3f lo, hi;
};

BoundingBox bounds(const std::vector<Eigen::Vector3f>& points) {
  BoundingBox b{points.front(), points.front()};
  for (const auto& p : points) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

}  // namespace

bool inside_by_ray_vote(const Eigen::Vector3f& p, const TriangleBvh& bvh, float reach) {
  int odd = 0;
  for (const Eigen::Vector3f& d : kVoteDirections) odd += int(bvh.count_crossings(p, p + d * reach) % 2);
  return odd >= 2;
}

platform::Status InlierSet::build(const SurfaceMesh& mesh, const std::vector<Eigen::Vector3f>& normals,
                                  const TriangleBvh& bvh, const InlierOptions& options) {
  inliers_.clear();
  stats_ = {};
  if (mesh.vertices.empty() || normals.size() != mesh.vertices.size())
    return platform::Status::error("inliers: " + std::to_string(mesh.vertices.size()) + " vertices but " +
                                   std::to_string(normals.size()) + " normals");
  const BoundingBox box = bounds(mesh.vertices);
  const float diagonal = (box.hi - box.lo).norm();
  const float radius = std::max(options.neighbourhood_fraction * diagonal, 1e-3F);
  const float band = 0.25F * radius;  // the cross-section's half-thickness
  const float reach = 2.0F * diagonal;
  // A point this close to the surface is no inlier: the parity of a segment ending on the
  // surface means nothing (found on a ring whose inward ray slid along a face).
  const float min_depth = 1e-3F * diagonal;
  auto usable = [&](const Eigen::Vector3f& c) {
    return c.allFinite() && !bvh.any_within(c, min_depth) && inside_by_ray_vote(c, bvh, reach);
  };

  PointKdTree vertex_tree;
  vertex_tree.build(mesh.vertices);
  std::vector<std::size_t> reps;
  std::vector<float> scratch;
  geometry::farthest_point_sample(mesh.vertices, options.representatives, reps, scratch);

  std::vector<std::uint32_t> neighbours, slab;
  for (std::size_t r = 0; r < reps.size(); ++r) {
    const Eigen::Vector3f& p_r = mesh.vertices[reps[r]];
    const Eigen::Vector3f& n_r = normals[reps[r]];
    vertex_tree.within(p_r, radius, neighbours);
    std::mt19937_64 rng(options.seed + r);
    Eigen::Vector3f plane = random_unit(rng);
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    // Eq. 8: the plane normal that is most nearly perpendicular to the normals of the vertices
    // on the plane, found as the smallest eigenvector of their second moment, re-cut until the
    // plane stops turning.
    for (std::size_t it = 0; it < options.max_iterations; ++it) {
      slab.clear();
      moment.setZero();
      for (std::uint32_t v : neighbours) {
        if (std::abs(plane.dot(mesh.vertices[v] - p_r)) > band || normals[v].squaredNorm() < 0.5F) continue;
        slab.push_back(v);
        const Eigen::Vector3d n = normals[v].cast<double>();
        moment += n * n.transpose();
      }
      if (slab.size() < 3) break;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moment);
      const Eigen::Vector3f next = eig.eigenvectors().col(0).cast<float>();
      const bool converged = std::abs(next.dot(plane)) > options.converged_cos;
      plane = next;
      if (converged) break;
    }
    bool found = false;
    if (slab.size() >= 3) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moment);
      // Normals must spread within the plane for their lines to meet: the middle eigenvalue of
      // the moment is their in-plane spread (zero when all are parallel, a flat wall).
      if (eig.eigenvalues()(1) > 0.05 * double(slab.size())) {
        // Eq. 9: sum over the slab of |(p - p_v) x n_v|^2 is minimised where
        // sum (I - n n^T) p = sum (I - n n^T) p_v; a small pull to the plane fixes the one free
        // direction (along the plane normal, where every line of the slab is nearly parallel).
        Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (std::uint32_t v : slab) {
          const Eigen::Vector3d n = normals[v].cast<double>();
          const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - n * n.transpose();
          a += proj;
          b += proj * mesh.vertices[v].cast<double>();
        }
        const Eigen::Vector3d pn = plane.cast<double>();
        const double pull = 1e-2 * double(slab.size());
        a += pull * pn * pn.transpose();
        b += pull * pn * pn.transpose() * p_r.cast<double>();
        const Eigen::Vector3f c = a.ldlt().solve(b).cast<float>();
        if ((c - p_r).norm() < 2.0F * radius && usable(c)) {
          inliers_.push_back(c);
          ++stats_.from_confluence;
          found = true;
        }
      }
    }
    if (!found && n_r.squaredNorm() > 0.5F) {
      // The surface behind the representative, straight in along its normal: halfway there is
      // inside a closed mesh.
      const Eigen::Vector3f far = p_r - n_r * reach;
      const float t = bvh.first_crossing(p_r, far, 1e-5F);
      if (t <= 1) {
        const Eigen::Vector3f c = p_r + (far - p_r) * (0.5F * t);
        if (usable(c)) {
          inliers_.push_back(c);
          ++stats_.from_inward_ray;
          found = true;
        }
      }
    }
    if (!found) ++stats_.rejected;
  }
  // Off every grid line: on an axis-aligned building a candidate and an inlier can share two
  // coordinates with a mesh vertex, and a segment through a vertex is counted by none or two of
  // its triangles. Half the minimum depth keeps each inlier inside.
  for (Eigen::Vector3f& c : inliers_) c += 0.5F * min_depth * kVoteDirections[0];
  if (inliers_.empty())
    return platform::Status::error("inliers: none of " + std::to_string(reps.size()) +
                                   " representatives has a point inside the mesh (not closed, or normals inward?)");
  tree_.build(inliers_);
  return platform::Status::ok();
}

bool InlierSet::inside(const Eigen::Vector3f& p, const TriangleBvh& bvh) const {
  if (tree_.size() == 0) return false;
  // The inlier is inside: an even number of crossings puts p on its side of the surface.
  return bvh.count_crossings(p, tree_.point(tree_.nearest(p))) % 2 == 0;
}

void SignedDistance::build(const SurfaceMesh& mesh, const TriangleBvh& bvh) {
  bvh_ = &bvh;
  triangles_ = mesh.triangles;
  const std::size_t nt = mesh.triangles.size();
  face_normals_.assign(nt, Eigen::Vector3f::Zero());
  edge_normals_.assign(nt, {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()});
  vertex_normals_.assign(mesh.vertices.size(), Eigen::Vector3f::Zero());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;  // undirected key, triangle * 3 + k
  edges.reserve(nt * 3);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3f& a = mesh.vertices[tri[0]];
    const Eigen::Vector3f& b = mesh.vertices[tri[1]];
    const Eigen::Vector3f& c = mesh.vertices[tri[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    face_normals_[t] = n;
    const std::array<Eigen::Vector3f, 3> corner{a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f e1 = (corner[std::size_t((k + 1) % 3)] - corner[std::size_t(k)]).normalized();
      const Eigen::Vector3f e2 = (corner[std::size_t((k + 2) % 3)] - corner[std::size_t(k)]).normalized();
      vertex_normals_[tri[std::size_t(k)]] += std::acos(std::clamp(e1.dot(e2), -1.0F, 1.0F)) * n;
      const std::uint32_t u = tri[std::size_t(k)], w = tri[std::size_t((k + 1) % 3)];
      edges.emplace_back((std::uint64_t(std::min(u, w)) << 32) | std::max(u, w), t * 3 + std::uint32_t(k));
    }
  }
  // An edge's pseudonormal is the sum of the normals of the (two) triangles that share it.
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    while (j < edges.size() && edges[j].first == edges[i].first) sum += face_normals_[edges[j++].second / 3];
    for (std::size_t k = i; k < j; ++k) edge_normals_[edges[k].second / 3][edges[k].second % 3] = sum;
    i = j;
  }
}

float SignedDistance::distance(const Eigen::Vector3f& p, float max_distance) const {
  const ClosestPoint c = bvh_->closest(p, max_distance);
  if (!std::isfinite(c.distance)) return c.distance;
  const auto& tri = triangles_[c.triangle];
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  switch (c.feature) {
    case ClosestFeature::kFace: n = face_normals_[c.triangle]; break;
    case ClosestFeature::kEdge0: n = edge_normals_[c.triangle][0]; break;
    case ClosestFeature::kEdge1: n = edge_normals_[c.triangle][1]; break;
    case ClosestFeature::kEdge2: n = edge_normals_[c.triangle][2]; break;
    case ClosestFeature::kVertex0: n = vertex_normals_[tri[0]]; break;
    case ClosestFeature::kVertex1: n = vertex_normals_[tri[1]]; break;
    case ClosestFeature::kVertex2: n = vertex_normals_[tri[2]]; break;
  }
  return (p - c.point).dot(n) < 0 ? -c.distance : c.distance;
}

bool inside_by_centroid_ray(const Eigen::Vector3f& p, const Eigen::Vector3f& centroid, const TriangleBvh& bvh) {
  return bvh.count_crossings(p, centroid) % 2 == 0;
}

double winding_number(const SurfaceMesh& mesh, const Eigen::Vector3f& p) {
  // Van Oosterom and Strackee's solid angle of each triangle seen from p.
  double total = 0;
  const Eigen::Vector3d q = p.cast<double>();
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>() - q;
    const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>() - q;
    const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>() - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * M_PI);
}

}  // namespace flyco::planning
