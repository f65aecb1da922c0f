// SPDX-License-Identifier: Apache-2.0
#pragma once
// Evaluation of a delivered mission, outside the onboard stack (issue "The closed loop", item
// 4): the paper's information completeness measured from what was delivered (the COLMAP model
// read back from the delivery folder: a 0.05 m cell of the true target surface counts when at
// least two delivered images see it in line of sight, within the camera range and at <= 70
// degrees incidence), its curve over the flight, and the shape completeness of each
// prediction (the share of the true surface the predicted surface reaches).
#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "flyco/delivery/image_recorder.hpp"
#include "flyco/hal/sim/coverage_evaluator.hpp"
#include "flyco/planning/point_kd_tree.hpp"

namespace flyco::sim_app {

struct TimedValue {
  double t_s = 0;
  double value = 0;
};

struct DeliveryEvaluation {
  platform::Status model = platform::Status::ok();  // reading the delivered COLMAP model back
  std::size_t images = 0;
  double completeness = 0;               // the paper's measure, over the whole delivery
  std::size_t surface_cells = 0;         // 0.05 m cells of the true surface the camera can reach
  std::vector<TimedValue> curve;         // completeness after each delivered image
};

// The true target's surface as the evaluations count it: a camera outside can never see the
// faces that lie on the ground facing down, so they are left out.
void drop_ground_faces(hal::sim::CoverageEvaluator& evaluator);

// Reads the COLMAP model in `dir` and replays its images, in order, against the true surface.
// `recorded` gives each image's time (the model itself has none).
DeliveryEvaluation evaluate_delivery(const hal::sim::World& world, std::uint32_t target, const std::filesystem::path& dir,
                                     const std::vector<delivery::RecordedImage>& recorded, double camera_range_m);

// Shape completeness of predictions: the share of the true surface (up to 20,000 points
// spread evenly over it) that has a predicted point within `tolerance_m`.
class PredictionScorer {
 public:
  PredictionScorer(const hal::sim::World& world, std::uint32_t target, double tolerance_m = 0.3);
  double score(const std::vector<Eigen::Vector3f>& predicted) const;
  const std::vector<Eigen::Vector3f>& truth() const { return truth_; }

 private:
  std::vector<Eigen::Vector3f> truth_;
  float tolerance_;
};

}  // namespace flyco::sim_app
