// SPDX-License-Identifier: Apache-2.0
#pragma once
// Is a candidate viewpoint inside the predicted mesh? (paper, "Fast generation of safe
// configuration space", Eqs. 8-9). Four answers, so that they can be compared on the same
// meshes:
//  - InlierSet: the paper's method. About 100 representative vertices (farthest-point sampled)
//    each get a point inside the mesh: the cutting plane through the representative whose normal
//    is least aligned with the neighbouring vertex normals (Eq. 8, iterated), and on it the
//    least-squares meeting point of the normal lines (Eq. 9). A candidate is inside when the
//    segment to its nearest inlier crosses the mesh an even number of times.
//  - SignedDistance: the closest point on the mesh and the sign from the angle-weighted
//    pseudonormal of the closest feature (Baerentzen and Aanaes, 2005): reliable, but each query
//    searches the whole neighbourhood of the surface.
//  - inside_by_centroid_ray: plain ray casting, the parity of crossings on the segment to the
//    mesh's centroid; wrong wherever the centroid is not inside or the segment leaves and
//    re-enters, which is the failure the paper's inliers remove.
//  - winding_number: the generalised winding number (Jacobson et al., 2013), the ground truth:
//    exact for closed meshes, robust to small defects, O(triangles) per query.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flyco/planning/point_kd_tree.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::planning {

struct InlierOptions {
  std::size_t representatives = 100;  // FPS-sampled vertices (paper: "e.g., 100")
  // Neighbourhood of a representative whose normals define its cutting plane, as a fraction of
  // the mesh's bounding-box diagonal.
  float neighbourhood_fraction = 0.08F;
  std::size_t max_iterations = 20;  // Eq. 8 iterations
  float converged_cos = 0.9998F;    // stop when the plane normal turns less than ~1 degree
  std::uint64_t seed = 7;           // the random starting plane normal
};

// Counts of how each inlier was found, for the benchmark and the log.
struct InlierStats {
  std::size_t from_confluence = 0;   // Eq. 9 solved and its point is inside
  std::size_t from_inward_ray = 0;   // normals (near) parallel or the confluence outside: midpoint
                                     // between the representative and the surface behind it
  std::size_t rejected = 0;          // no inside point found
};

class InlierSet {
 public:
  // `normals` are the mesh's unit vertex normals (outward). Errors: no inlier could be found
  // (the mesh is not closed, or is inside out).
  platform::Status build(const SurfaceMesh& mesh, const std::vector<Eigen::Vector3f>& normals, const TriangleBvh& bvh,
                         const InlierOptions& options = {});

  bool inside(const Eigen::Vector3f& p, const TriangleBvh& bvh) const;

  const std::vector<Eigen::Vector3f>& points() const { return inliers_; }
  const InlierStats& stats() const { return stats_; }

 private:
  std::vector<Eigen::Vector3f> inliers_;
  PointKdTree tree_;
  InlierStats stats_;
};

class SignedDistance {
 public:
  void build(const SurfaceMesh& mesh, const TriangleBvh& bvh);
  // Negative inside; +infinity when nothing lies within max_distance.
  float distance(const Eigen::Vector3f& p, float max_distance = 1e6F) const;
  bool inside(const Eigen::Vector3f& p) const { return distance(p) < 0; }

 private:
  const TriangleBvh* bvh_ = nullptr;
  std::vector<Eigen::Vector3f> face_normals_;
  std::vector<std::array<Eigen::Vector3f, 3>> edge_normals_;  // per triangle, edge k = corner k -> k+1
  std::vector<Eigen::Vector3f> vertex_normals_;               // angle-weighted
  std::vector<std::array<std::uint32_t, 3>> triangles_;
};

bool inside_by_centroid_ray(const Eigen::Vector3f& p, const Eigen::Vector3f& centroid, const TriangleBvh& bvh);

// Sum of the solid angles the triangles subtend at p over 4 pi: 1 inside a closed outward mesh,
// 0 outside.
double winding_number(const SurfaceMesh& mesh, const Eigen::Vector3f& p);

// Majority of three parity tests along spread-out directions; the inlier checks use it.
bool inside_by_ray_vote(const Eigen::Vector3f& p, const TriangleBvh& bvh, float reach);

}  // namespace flyco::planning
