// SPDX-License-Identifier: Apache-2.0
#include "truth_predictor.hpp"

#include "delivery_evaluation.hpp"

#include "flyco/planning/surface_mesh.hpp"
#include "flyco/planning/viewpoint_generation.hpp"
#include "flyco/prediction/predicted_surface.hpp"

namespace flyco::sim_app {
namespace {

constexpr float kPointSpacing = 0.2F;  // m, the dense points' spacing (the geometric predictor's rho_min order)

}  // namespace

platform::Status TruthPredictor::load(const std::string& path, const hal::sim::Placement& placement, std::unique_ptr<TruthPredictor>& out) {
  hal::sim::TriangleMesh mesh;
  if (auto s = load_placed_mesh(path, placement, mesh); !s) return s;
  auto p = std::unique_ptr<TruthPredictor>(new TruthPredictor());
  planning::SurfaceMesh surface;
  for (const auto& v : mesh.vertices) {
    p->vertices_.emplace_back(v[0], v[1], v[2]);
    surface.vertices.emplace_back(v[0], v[1], v[2]);
  }
  p->triangles_ = mesh.triangles;
  surface.triangles = mesh.triangles;
  if (auto s = planning::check_mesh(surface); !s.is_ok())
    return platform::Status::error("true mesh " + path + " is not a closed surface the planner takes: " + s.message());
  if (p->vertices_.size() > prediction::SurfaceLimits::kMaxVertices || p->triangles_.size() > prediction::SurfaceLimits::kMaxTriangles)
    return platform::Status::error("true mesh " + path + " is larger than a prediction response may be");
  float spacing = kPointSpacing;
  planning::CoverageTargets dense = planning::sample_surface(surface, spacing);
  while (dense.points.size() > prediction::SurfaceLimits::kMaxPoints) dense = planning::sample_surface(surface, spacing *= 1.5F);
  for (const auto& q : dense.points) p->points_.push_back(q.cast<double>());
  out = std::move(p);
  return platform::Status::ok();
}

platform::Status TruthPredictor::predict(const prediction::PredictionRequest& request, prediction::PredictedSurface& out) {
  const prediction::Normalisation& n = request.normalisation;
  out.points.clear();
  out.vertices.clear();
  for (const auto& q : points_) out.points.push_back(n.to_local(q));
  for (const auto& v : vertices_) out.vertices.push_back(n.to_local(v));
  out.triangles = triangles_;
  return platform::Status::ok();
}

}  // namespace flyco::sim_app
