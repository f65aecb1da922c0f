// SPDX-License-Identifier: Apache-2.0
#pragma once
// From a completed surface to what the planner and the response need: dense points at spacing
// rho (paper: inference-time densification to rho_min) and a closed mesh. Shared by the
// geometric predictor (which has its own carved solid) and learned back ends (which output a
// completed point set, P_comp).
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "flyco/platform/status.hpp"
#include "flyco/prediction/predicted_surface.hpp"
#include "flyco/prediction/solid_mesher.hpp"

namespace flyco::prediction {

struct DensifyOptions {
  float rho = 0.05F;  // normalised sample spacing
  float ground_z = std::numeric_limits<float>::quiet_NaN();  // normalised; NaN: no ground face
  float ground_band = 0;  // faces facing down within this of the ground get no samples
  std::uint32_t seed = 1;
  const std::vector<std::uint8_t>* skip_vertices = nullptr;  // triangles touching these get none
};

// `out` = `kept` followed by area-uniform samples of `mesh` (about one per rho^2) that lie
// farther than rho from every kept point, within SurfaceLimits::kMaxPoints (rho grows if the
// mesh needs more).
void densify_surface(std::span<const Eigen::Vector3f> kept, const SolidMesh& mesh, const DensifyOptions& options,
                     std::vector<Eigen::Vector3f>& out);

struct PointSurfaceConfig {
  int max_cells_per_axis = 96;
};

// A complete point set (normalised) made into a surface: occupied cells at about the points'
// spacing, closed by one cell, enclosed cavities filled, meshed; the points kept and the mesh
// sampled at `rho` between them.
platform::Status surface_from_points(std::span<const Eigen::Vector3f> points, float rho, float ground_z,
                                     const PointSurfaceConfig& config, PredictedSurface& out);

}  // namespace flyco::prediction
