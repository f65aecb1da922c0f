// SPDX-License-Identifier: Apache-2.0
#include "prediction_scorer.hpp"

#include <algorithm>
#include <utility>

#include "flyco/planning/triangle_bvh.hpp"

namespace flyco::sim_app {

PredictionScorer::PredictionScorer(std::vector<Eigen::Vector3f> truth, double tolerance_m)
    : truth_(std::move(truth)), tolerance_(float(tolerance_m)) {
  truth_.erase(std::remove_if(truth_.begin(), truth_.end(), [](const Eigen::Vector3f& p) { return !p.allFinite(); }), truth_.end());
}

double PredictionScorer::score(const planning::SurfaceMesh& predicted) const {
  if (truth_.empty() || predicted.triangles.empty()) return 0.0;
  planning::TriangleBvh bvh;
  bvh.build(predicted);
  std::size_t reached = 0;
  for (const Eigen::Vector3f& p : truth_) reached += bvh.any_within(p, tolerance_) ? 1 : 0;
  return double(reached) / double(truth_.size());
}

}  // namespace flyco::sim_app
