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
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flyco/delivery/image_recorder.hpp"
#include "flyco/hal/sim/coverage_evaluator.hpp"
#include "flyco/hal/sim/scene.hpp"

namespace flyco::sim_app {

// m: a mesh closer than this to the drone is a contact (the paper's success rule, the issue's
// drone radius); no camera sees the surface from nearer.
inline constexpr double kContactRadiusM = 0.55;

struct TimedValue {
  double t_s = 0;
  double value = 0;
};

// Where the delivery fell short: the true surface's 0.05 m cells no two delivered images
// recalled, as a share of all cells and split by which way the surface faces, with a point per
// missed cell (thinned evenly to at most 20,000) for the report's plots.
struct MissedShares {
  double all = 0;            // of all cells
  double facing_up = 0;      // of all cells: normal z > 0.5 (roofs)
  double facing_side = 0;    // of all cells: walls and steep faces
  double facing_down = 0;    // of all cells: normal z < -0.5 (eaves, overhangs)
  double seen_once = 0;      // of all cells: in line of sight of exactly one image (one short)
};
struct MissedSurface {
  MissedShares shares;
  std::vector<Eigen::Vector3f> points;
};

struct DeliveryEvaluation {
  platform::Status model = platform::Status::ok();  // reading the delivered COLMAP model back
  std::size_t images = 0;
  double completeness = 0;               // the paper's measure, over the whole delivery
  std::size_t surface_cells = 0;         // 0.05 m cells of the true surface the camera can reach
  std::vector<TimedValue> curve;         // completeness after each delivered image
  MissedSurface missed;
};

// Loads a mesh file with a scene placement (world frame); an error names the file.
platform::Status load_placed_mesh(const std::string& path, const hal::sim::Placement& placement, hal::sim::TriangleMesh& out);

// The true target's surface as the evaluations count it: the scene's outer mesh of the target
// when it has one (a building's mesh has floors and the inner side of its walls, which no
// camera outside reaches), else the target's own mesh; always without the faces that lie on
// the ground facing down, nor those no camera at or above 1 m and at least the drone's radius
// away could see within the incidence limit and range (planning::seeable_from_above: the house
// row's floor undersides, 0.3-0.75 m up, were 6 % of its cells and capped every method at
// 94 %). Occlusion is by the world as it is.
struct TruthSurface {
  const hal::sim::World* world = nullptr;
  std::uint32_t target = 0;
  std::optional<hal::sim::TriangleMesh> outer;
  hal::sim::CoverageEvaluator evaluator(const hal::sim::CoverageConfig& config) const;
};
platform::Status load_truth_surface(const hal::sim::Scene& scene, const hal::sim::World& world, std::uint32_t target, TruthSurface& out);

// Reads the COLMAP model in `dir` and replays its images, in order, against the true surface.
// `recorded` gives each image's time (the model itself has none).
DeliveryEvaluation evaluate_delivery(const TruthSurface& truth, const std::filesystem::path& dir,
                                     const std::vector<delivery::RecordedImage>& recorded, double camera_range_m);

// Points for the prediction score (prediction_scorer.hpp): the true surface sampled at 0.2 m,
// at most 20,000 of them, evenly strided (the score runs on the lockstep driver's thread, and a
// large structure at 0.2 m has hundreds of thousands).
std::vector<Eigen::Vector3f> truth_points_for_scoring(const TruthSurface& truth);

}  // namespace flyco::sim_app
