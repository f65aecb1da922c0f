// SPDX-License-Identifier: Apache-2.0
#pragma once
// Ground truth for how much of the target the camera has seen, kept outside the onboard stack.
// The target's surface is sampled at about 0.05 m; a view sees a sample when it is inside the
// camera frustum, in line of sight, within range, and at no more than the incidence limit from
// its surface normal. A sample counts as observed once `min_views` views have seen it.
//  - completeness(): the observed share of the surface area;
//  - grid_completeness(): the paper's information completeness ("Comparisons with
//    State-of-the-Art Methods"): the surface voxelised on a 0.05 m grid, a cell recalled when
//    `min_views` distinct views see some part of it in line of sight (two for photogrammetry:
//    a point needs two rays to be triangulated), as a share of all occupied cells.
#include <cstdint>
#include <utility>
#include <vector>

#include "flyco/hal/camera.hpp"
#include "flyco/hal/sim/lidar_sim.hpp"
#include "flyco/hal/sim/world.hpp"

namespace flyco::hal::sim {

struct CoverageConfig {
  double grid = 0.05;               // m, sample spacing
  double max_range = 30.0;          // m, beyond this a view does not count
  double max_incidence_deg = 70.0;  // between the view ray and the surface normal
  int min_views = 1;                // views a sample (or cell) needs to count
};

struct SurfaceSample {
  std::array<float, 3> position{};
  std::array<float, 3> normal{};
  float area = 0;  // m^2 this sample stands for
  std::uint32_t triangle = 0;
  std::uint32_t cell = 0;    // index of its 0.05 m grid cell
  std::uint16_t views = 0;   // views that saw it (saturates at min_views)
  bool observed = false;     // views >= min_views
};

class CoverageEvaluator {
 public:
  CoverageEvaluator(const World& world, std::uint32_t target_id, CoverageConfig config = {});
  // The same measure over `surface` (world frame) instead of a world object's mesh, occluded by
  // everything in `world`: for a target whose mesh has faces no camera outside can reach, its
  // outside as a closed surface (see SceneObject::outer_mesh_path).
  CoverageEvaluator(const World& world, const TriangleMesh& surface, CoverageConfig config = {});

  // Marks what a camera at `pose` (optical frame -> world) with `intrinsics` sees now; returns
  // how many samples became observed.
  std::size_t observe(const SensorPose& pose, const CameraIntrinsics& intrinsics);

  // Leaves out the samples `keep` refuses, from the surface and from what counts as observed:
  // for meshes with faces no camera outside can see (interior floors, walls inside the shell).
  // Call before the first observe(): cells are rebuilt from the samples kept.
  template <class Keep>
  void restrict_to(Keep keep) {
    std::vector<SurfaceSample> kept;
    total_area_ = observed_area_ = 0;
    for (const SurfaceSample& s : samples_) {
      if (!keep(s)) continue;
      kept.push_back(s);
      total_area_ += s.area;
      if (s.observed) observed_area_ += s.area;
    }
    samples_ = std::move(kept);
    build_cells();
  }

  double completeness() const { return total_area_ > 0 ? observed_area_ / total_area_ : 0.0; }
  double grid_completeness() const { return cell_views_.empty() ? 0.0 : double(cells_recalled_) / double(cell_views_.size()); }
  std::size_t cell_count() const { return cell_views_.size(); }
  // Whether grid cell `cell` (SurfaceSample::cell) has been seen by min_views distinct views.
  bool cell_recalled(std::uint32_t cell) const { return cell_views(cell) >= config_.min_views; }
  // Distinct views that saw grid cell `cell`, counted up to min_views.
  int cell_views(std::uint32_t cell) const { return cell < cell_views_.size() ? int(cell_views_[cell]) : 0; }
  double surface_area() const { return total_area_; }
  const std::vector<SurfaceSample>& samples() const { return samples_; }

 private:
  const World& world_;
  std::uint32_t target_id_;
  CoverageConfig config_;
  void sample(const TriangleMesh& mesh);
  void build_cells();

  std::vector<SurfaceSample> samples_;
  std::vector<std::uint16_t> cell_views_;     // distinct views per cell (saturating)
  std::vector<std::uint32_t> cell_last_view_; // the view that last counted for the cell
  std::uint32_t view_number_ = 0;
  std::size_t cells_recalled_ = 0;
  double total_area_ = 0;
  double observed_area_ = 0;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<std::uint32_t> candidates_;
};

}  // namespace flyco::hal::sim
