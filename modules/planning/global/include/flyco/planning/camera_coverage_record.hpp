// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the camera has seen of the target so far, onboard: the planner's ObservedSurface (it
// plans only for the rest) and the mission's completion measure (the share of the predicted
// surface seen). Each camera view marks the coverage targets of the current predicted mesh it
// sees as the paper's completeness counts them (with the planner's incidence margin,
// kPlannedIncidenceDeg): in the image, within range, at an incidence of at most
// max_incidence_deg, with no mesh triangle in between. Marks are kept per world cell
// and facing (the normal's nearest of six axis directions), so they outlive the prediction
// that produced them: the next prediction's targets fall near, not on, the old ones, and a
// target counts as seen when a cell next to it holds a mark facing within 70 degrees of its
// normal. The facing keeps the far side of a thin predicted wall from counting as seen.
#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_set>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/triangle_bvh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning {

struct PinholeView {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  // optical frame (x right, y down, z forward)
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px
  int width = 0, height = 0;              // px
};

struct CameraCoverageConfig {
  float cell = 0.35F;               // m; a target counts as seen with a marked cell within one cell
  float min_range = 0.5F;           // m
  float max_range = 8.0F;           // m (the planner's camera range)
  float max_incidence_deg = kPlannedIncidenceDeg;  // between the surface normal and the ray to the camera
};

class CameraCoverageRecord final : public ObservedSurface {
 public:
  explicit CameraCoverageRecord(CameraCoverageConfig config = {}) : c_(config) {}

  // Marks what `view` sees of `targets`, occluded by the triangles in `bvh` (the predicted
  // mesh). Returns how many targets it saw. A view that is not finite is ignored.
  std::size_t add_view(const PinholeView& view, const CoverageTargets& targets, const TriangleBvh& bvh);

  bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const override;
  // Area-weighted share of `targets` observed (0 for none).
  double covered_share(const CoverageTargets& targets) const;
  std::size_t marked_cells() const { return cells_.size(); }
  void clear() { cells_.clear(); }

 private:
  std::uint64_t key(const Eigen::Vector3i& c, int facing) const;
  Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const;

  CameraCoverageConfig c_;
  std::unordered_set<std::uint64_t> cells_;
};

}  // namespace flyco::planning
