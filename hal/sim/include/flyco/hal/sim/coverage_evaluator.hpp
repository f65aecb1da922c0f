// SPDX-License-Identifier: Apache-2.0
#pragma once
// Ground truth for how much of the target the camera has seen, kept outside the onboard stack.
// The target's surface is sampled on a grid of about 0.05 m; a sample counts as observed once
// it has been inside the camera frustum, in line of sight, within range, and seen at no more
// than the incidence limit from its surface normal. Completeness is the observed share of the
// surface area.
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
};

struct SurfaceSample {
  std::array<float, 3> position{};
  std::array<float, 3> normal{};
  float area = 0;  // m^2 this sample stands for
  std::uint32_t triangle = 0;
  bool observed = false;
};

class CoverageEvaluator {
 public:
  CoverageEvaluator(const World& world, std::uint32_t target_id, CoverageConfig config = {});

  // Marks what a camera at `pose` (optical frame -> world) with `intrinsics` sees now; returns
  // how many samples became observed.
  std::size_t observe(const SensorPose& pose, const CameraIntrinsics& intrinsics);

  // Leaves out the samples `keep` refuses, from the surface and from what counts as observed:
  // for meshes with faces no camera outside can see (interior floors, walls inside the shell).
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
  }

  double completeness() const { return total_area_ > 0 ? observed_area_ / total_area_ : 0.0; }
  double surface_area() const { return total_area_; }
  const std::vector<SurfaceSample>& samples() const { return samples_; }

 private:
  const World& world_;
  std::uint32_t target_id_;
  CoverageConfig config_;
  std::vector<SurfaceSample> samples_;
  double total_area_ = 0;
  double observed_area_ = 0;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<std::uint32_t> candidates_;
};

}  // namespace flyco::hal::sim
