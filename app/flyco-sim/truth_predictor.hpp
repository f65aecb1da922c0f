// SPDX-License-Identifier: Apache-2.0
#pragma once
// The upper bound of the benchmark (issue "The closed loop", item 5c): a "predictor" that
// answers every request with the true target's closed surface (tests/data/closed, the outside
// of the structure as a perfect predictor would give it), placed where the scene puts the
// target. It stands behind the same link and the same pipeline as the real predictors, so the
// flight differs from ours only in the geometry the planner gets.
#include <memory>
#include <string>
#include <vector>

#include "flyco/hal/sim/world.hpp"
#include "flyco/prediction/predictor.hpp"

namespace flyco::sim_app {

class TruthPredictor final : public prediction::Predictor {
 public:
  // Loads `path` (any mesh assimp reads) with the target's `placement`; an error names the file.
  static platform::Status load(const std::string& path, const hal::sim::Placement& placement, std::unique_ptr<TruthPredictor>& out);

  std::string name() const override { return "true mesh (upper bound)"; }
  platform::Status predict(const prediction::PredictionRequest& request, prediction::PredictedSurface& out) override;

 private:
  std::vector<Eigen::Vector3d> vertices_, points_;  // world frame
  std::vector<std::array<std::uint32_t, 3>> triangles_;
};

}  // namespace flyco::sim_app
