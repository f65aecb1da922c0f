// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shape completeness of a prediction (the report's "prediction" curve, issue "The closed
// loop", item 4): the share of the true target surface that the predicted surface reaches.
// Evaluation only, outside the onboard stack: the truth comes from the simulator's meshes.
#include <vector>

#include <Eigen/Core>

#include "flyco/planning/surface_mesh.hpp"

namespace flyco::sim_app {

// A true point counts when some predicted *triangle* comes within `tolerance_m` of it. (It was
// measured to the predicted points: they are rho_min = 0.5 m apart, so a true point midway
// between them, or a prediction standing 0.2 m off the wall, read as missed, and the score sat
// at 30-45 % where the camera saw 95 % of the truth.)
class PredictionScorer {
 public:
  // `truth`: points spread evenly over the true surface (delivery_evaluation's
  // truth_points_for_scoring gives at most 20,000 of them). Non-finite points are dropped.
  explicit PredictionScorer(std::vector<Eigen::Vector3f> truth, double tolerance_m = 0.3);

  // In [0, 1]; 0 for an empty prediction or an empty truth.
  double score(const planning::SurfaceMesh& predicted) const;
  const std::vector<Eigen::Vector3f>& truth() const { return truth_; }

 private:
  std::vector<Eigen::Vector3f> truth_;
  float tolerance_;
};

}  // namespace flyco::sim_app
